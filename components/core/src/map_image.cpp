#include "semmap/core/map_server.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "semmap/core/io_error.hpp"
#include "semmap/core/mapped_file.hpp"

namespace semmap {
namespace {

namespace fs = std::filesystem;

// ---------------------------------------------------------------- PGM

// Largest width or height accepted: far above any real map, small enough that width * height
// cannot overflow.
constexpr unsigned long kMaxPgmSide = 1u << 20;

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f'; }
bool is_digit(char c) { return c >= '0' && c <= '9'; }

// The next few bytes, printable, for error messages.
std::string token_at(std::string_view bytes, std::size_t pos) {
  std::string token;
  for (; pos < bytes.size() && !is_space(bytes[pos]) && token.size() < 24; ++pos) {
    const unsigned char c = static_cast<unsigned char>(bytes[pos]);
    token += (c >= 0x20 && c < 0x7f) ? static_cast<char>(c) : '?';
  }
  return token;
}

// Reads the Netpbm header and plain-format numbers: whitespace and '#' comments between tokens.
class PgmReader {
 public:
  PgmReader(std::string_view bytes, const std::string& file) : bytes_(bytes), file_(file) {}

  void skip_space_and_comments() {
    while (pos_ < bytes_.size()) {
      const char c = bytes_[pos_];
      if (c == '#') {
        while (pos_ < bytes_.size() && bytes_[pos_] != '\n') ++pos_;
      } else if (is_space(c)) {
        if (c == '\n') ++line_;
        ++pos_;
      } else {
        break;
      }
    }
  }

  // An unsigned decimal number no larger than max_value.
  unsigned long number(const std::string& what, unsigned long max_value) {
    skip_space_and_comments();
    if (pos_ >= bytes_.size()) throw ParseError(file_, line_, "truncated: missing " + what);
    if (!is_digit(bytes_[pos_])) {
      throw ParseError(file_, line_, what + " must be a non-negative integer, got '" + token_at(bytes_, pos_) + "'");
    }
    const std::size_t start = pos_;
    unsigned long value = 0;
    for (; pos_ < bytes_.size() && is_digit(bytes_[pos_]); ++pos_) {
      value = value * 10 + static_cast<unsigned long>(bytes_[pos_] - '0');
      if (value > max_value) {
        throw ParseError(file_, line_, what + " " + token_at(bytes_, start) + " is larger than " + std::to_string(max_value));
      }
    }
    if (pos_ < bytes_.size() && !is_space(bytes_[pos_]) && bytes_[pos_] != '#') {
      throw ParseError(file_, line_, what + " must be a non-negative integer, got '" + token_at(bytes_, start) + "'");
    }
    return value;
  }

  std::string_view bytes_;
  const std::string& file_;
  std::size_t pos_ = 0;
  std::size_t line_ = 1;
};

// A map of width x height cells, checked before its pixels are allocated.
void check_image_cells(const std::string& file, std::size_t line, std::uint64_t width, std::uint64_t height,
                       const ResourceLimits& limits) {
  // Each side is below 2^32 here, so the product cannot overflow 64 bits.
  if (width * height > limits.max_grid_cells) {
    throw ParseError(file, line, "the image is " + std::to_string(width) + " x " + std::to_string(height) + " = " +
                                     std::to_string(width * height) + " cells, more than the limit max_grid_cells = " +
                                     std::to_string(limits.max_grid_cells));
  }
}

std::uint32_t big_endian32(std::string_view bytes, std::size_t at) {
  std::uint32_t v = 0;
  for (std::size_t i = 0; i < 4; ++i) v = (v << 8) | static_cast<unsigned char>(bytes[at + i]);
  return v;
}

std::uint32_t little_endian(std::string_view bytes, std::size_t at, std::size_t count) {
  std::uint32_t v = 0;
  for (std::size_t i = count; i-- > 0;) v = (v << 8) | static_cast<unsigned char>(bytes[at + i]);
  return v;
}

// The size the image's header states, read before OpenCV decodes (and allocates) anything: PNG
// (IHDR, the first chunk) and BMP. Other formats are refused: their size is not checked.
void check_header_size(std::string_view bytes, const std::string& path, const ResourceLimits& limits) {
  static constexpr char kPngMagic[] = "\x89PNG\r\n\x1a\n";
  if (bytes.size() >= 8 && bytes.substr(0, 8) == std::string_view(kPngMagic, 8)) {
    if (bytes.size() < 24 || bytes.substr(12, 4) != "IHDR") throw ParseError(path, 0, "PNG without an IHDR header chunk");
    check_image_cells(path, 0, big_endian32(bytes, 16), big_endian32(bytes, 20), limits);
    return;
  }
  if (bytes.size() >= 2 && bytes.substr(0, 2) == "BM") {
    if (bytes.size() < 26) throw ParseError(path, 0, "truncated BMP header");
    const bool core_header = little_endian(bytes, 14, 4) == 12;  // OS/2 BITMAPCOREHEADER: 16-bit sides
    const std::uint32_t width = little_endian(bytes, 18, core_header ? 2 : 4);
    std::uint32_t height = little_endian(bytes, core_header ? 20 : 22, core_header ? 2 : 4);
    if (!core_header && (height & 0x80000000u) != 0) height = ~height + 1;  // negative: stored top-down
    if (!core_header && (width & 0x80000000u) != 0) throw ParseError(path, 0, "BMP with a negative width");
    check_image_cells(path, 0, width, height, limits);
    return;
  }
  throw ParseError(path, 0, "not a PGM, PNG or BMP image (the map image formats whose size is checked before decoding)");
}

// ---------------------------------------------------------------- OpenCV

template <class Sample>
void copy_samples(const cv::Mat& mat, MapImage& image) {
  const int c = image.channels;
  image.samples.resize(static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height) *
                       static_cast<std::size_t>(c));
  std::uint16_t* out = image.samples.data();
  for (int row = 0; row < image.height; ++row) {
    const Sample* in = mat.ptr<Sample>(row);
    for (int col = 0; col < image.width; ++col, in += c, out += c) {
      if (c >= 3) {  // OpenCV stores BGR(A); MapImage is RGB(A)
        out[0] = in[2];
        out[1] = in[1];
        out[2] = in[0];
        if (c == 4) out[3] = in[3];
      } else {
        for (int k = 0; k < c; ++k) out[k] = in[k];
      }
    }
  }
}

MapImage read_with_opencv(std::string_view bytes, const std::string& path, const ResourceLimits& limits) {
  check_header_size(bytes, path, limits);
  cv::Mat mat;
  try {
    // UNCHANGED keeps the alpha channel and 16-bit depth, which map_server's semantics need.
    // imdecode only reads the buffer, the mapped file.
    const cv::Mat encoded(1, static_cast<int>(bytes.size()), CV_8U, const_cast<char*>(bytes.data()));
    mat = cv::imdecode(encoded, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    throw ParseError(path, 0, std::string("cannot decode the image: ") + e.what());
  }
  if (mat.empty()) throw ParseError(path, 0, "cannot decode the image (damaged, or not a format OpenCV reads)");
  MapImage image;
  image.width = mat.cols;
  image.height = mat.rows;
  image.channels = mat.channels();
  if (image.channels < 1 || image.channels > 4) {
    throw ParseError(path, 0, "unsupported image with " + std::to_string(image.channels) + " channels");
  }
  if (mat.depth() == CV_8U) {
    image.maxval = 255;
    copy_samples<std::uint8_t>(mat, image);
  } else if (mat.depth() == CV_16U) {
    image.maxval = 65535;
    copy_samples<std::uint16_t>(mat, image);
  } else {
    throw ParseError(path, 0, "unsupported sample type: only 8- and 16-bit integer images are maps");
  }
  return image;
}

}  // namespace

// ---------------------------------------------------------------- PGM

MapImage parse_pgm(std::string_view bytes, const std::string& file, const ResourceLimits& limits) {
  if (bytes.size() < 2 || bytes[0] != 'P' || (bytes[1] != '5' && bytes[1] != '2')) {
    throw ParseError(file, 1, "not a PGM: expected magic P5 (binary) or P2 (plain), got '" + token_at(bytes, 0) + "'");
  }
  const bool plain = bytes[1] == '2';
  PgmReader reader(bytes, file);
  reader.pos_ = 2;
  if (reader.pos_ < bytes.size() && !is_space(bytes[reader.pos_]) && bytes[reader.pos_] != '#') {
    throw ParseError(file, 1, "not a PGM: magic '" + token_at(bytes, 0) + "' is not followed by whitespace");
  }
  MapImage image;
  const unsigned long width = reader.number("width", kMaxPgmSide);
  const unsigned long height = reader.number("height", kMaxPgmSide);
  const std::size_t size_line = reader.line_;
  const unsigned long maxval = reader.number("maxval", 65535);
  if (width == 0 || height == 0) {
    throw ParseError(file, size_line, "width and height must be > 0 (got " + std::to_string(width) + " x " +
                                             std::to_string(height) + ")");
  }
  check_image_cells(file, size_line, width, height, limits);
  if (maxval == 0) throw ParseError(file, reader.line_, "maxval must be in [1, 255] (got 0)");
  if (maxval > 255) {
    throw ParseError(file, reader.line_, "16-bit PGM (maxval " + std::to_string(maxval) + ") is not supported: maxval must be <= 255");
  }
  image.width = static_cast<int>(width);
  image.height = static_cast<int>(height);
  image.maxval = static_cast<int>(maxval);
  image.channels = 1;
  const std::size_t count = width * height;
  if (!plain) {
    // Exactly one whitespace byte separates maxval from the raster.
    if (reader.pos_ >= bytes.size()) throw ParseError(file, reader.line_, "truncated: no pixel data after the header");
    if (!is_space(bytes[reader.pos_])) {
      throw ParseError(file, reader.line_, "maxval must be followed by one whitespace byte, got '" + token_at(bytes, reader.pos_) + "'");
    }
    const std::size_t data = reader.pos_ + 1;
    const std::size_t available = bytes.size() - data;
    if (available < count) {
      throw ParseError(file, 0, "truncated pixel data: expected " + std::to_string(count) + " bytes (" +
                                    std::to_string(width) + " x " + std::to_string(height) + "), found " +
                                    std::to_string(available));
    }
    image.samples.resize(count);
    for (std::size_t i = 0; i < count; ++i) {
      const auto value = static_cast<unsigned char>(bytes[data + i]);
      if (value > maxval) {
        throw ParseError(file, 0, "pixel (" + std::to_string(i % width) + ", " + std::to_string(i / width) + ") = " +
                                      std::to_string(value) + " exceeds maxval " + std::to_string(maxval));
      }
      image.samples[i] = value;
    }
    return image;
  }
  // Plain: every value needs a digit and a separator, so a short file is known before allocating.
  const std::size_t remaining = bytes.size() - reader.pos_;
  if (count > (remaining + 1) / 2) {
    throw ParseError(file, reader.line_, "truncated pixel data: " + std::to_string(count) +
                                             " values cannot fit in the remaining " + std::to_string(remaining) + " bytes");
  }
  image.samples.resize(count);
  for (std::size_t i = 0; i < count; ++i) {
    reader.skip_space_and_comments();
    if (reader.pos_ >= bytes.size()) {
      throw ParseError(file, reader.line_, "truncated pixel data: " + std::to_string(i) + " of " + std::to_string(count) + " values");
    }
    const std::string what = "pixel (" + std::to_string(i % width) + ", " + std::to_string(i / width) + ")";
    image.samples[i] = static_cast<std::uint16_t>(reader.number(what, maxval));
  }
  return image;
}

MapImage read_pgm(const std::string& path, const ResourceLimits& limits) {
  const MappedFile file(path, limits);
  return parse_pgm(file.bytes(), path, limits);
}

MapImage read_map_image(const std::string& path, const ResourceLimits& limits) {
  const MappedFile file(path, limits);
  const std::string_view bytes = file.bytes();
  std::string extension = fs::path(path).extension().string();
  for (char& c : extension) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  const bool pgm_magic = bytes.size() >= 2 && bytes[0] == 'P' && (bytes[1] == '2' || bytes[1] == '5');
  if (pgm_magic || extension == ".pgm") return parse_pgm(bytes, path, limits);
  return read_with_opencv(bytes, path, limits);
}

}  // namespace semmap
