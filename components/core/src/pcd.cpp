#include "semmap/core/pcd.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <vector>

#include "semmap/core/bounded_file.hpp"
#include "semmap/core/io_error.hpp"
#include "semmap/core/lzf.hpp"
#include "semmap/core/mapped_file.hpp"

namespace semmap {
namespace {

struct Field {
  std::string name;
  std::size_t size = 0;   // bytes per element
  char type = 'F';        // F float, I signed, U unsigned
  std::size_t count = 1;  // elements
  std::size_t offset = 0; // bytes from the start of a record (binary layout)
};

struct Header {
  std::vector<Field> fields;
  std::size_t width = 0, height = 1, points = 0;
  bool has_points = false;
  double viewpoint[7] = {0, 0, 0, 1, 0, 0, 0};
  std::string data;
  std::size_t record_size = 0;
  std::size_t data_offset = 0;  // bytes from the start of the file
};

std::vector<std::string> split(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> words;
  for (std::string w; in >> w;) words.push_back(w);
  return words;
}

std::size_t parse_count(const std::string& word, const std::string& file, std::size_t line, const char* what) {
  std::size_t value = 0;
  std::size_t used = 0;
  try {
    if (!word.empty() && word[0] == '-') throw std::invalid_argument("negative");
    value = std::stoull(word, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != word.size() || word.empty()) {
    throw ParseError(file, line, std::string(what) + " must be a non-negative integer, got '" + word + "'");
  }
  return value;
}

Header parse_header(std::string_view bytes, const std::string& file) {
  Header h;
  std::size_t pos = 0;
  std::size_t line_no = 0;
  std::vector<std::size_t> sizes, counts;
  std::vector<char> types;
  std::size_t size_line = 0, type_line = 0;
  while (pos < bytes.size()) {
    std::size_t eol = bytes.find('\n', pos);
    if (eol == std::string::npos) eol = bytes.size();
    std::string line(bytes.substr(pos, eol - pos));
    pos = eol + 1;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    auto words = split(line);
    if (words.empty() || words[0][0] == '#') continue;
    const std::string& key = words[0];
    if (key == "VERSION") {
      continue;
    } else if (key == "FIELDS" || key == "COLUMNS") {
      h.fields.clear();
      for (std::size_t i = 1; i < words.size(); ++i) h.fields.push_back(Field{words[i]});
    } else if (key == "SIZE") {
      size_line = line_no;
      for (std::size_t i = 1; i < words.size(); ++i) {
        std::size_t s = parse_count(words[i], file, line_no, "SIZE");
        if (s != 1 && s != 2 && s != 4 && s != 8) {
          throw ParseError(file, line_no, "SIZE must be 1, 2, 4 or 8, got " + words[i]);
        }
        sizes.push_back(s);
      }
    } else if (key == "TYPE") {
      type_line = line_no;
      for (std::size_t i = 1; i < words.size(); ++i) {
        if (words[i] != "F" && words[i] != "I" && words[i] != "U") {
          throw ParseError(file, line_no, "TYPE must be F, I or U, got " + words[i]);
        }
        types.push_back(words[i][0]);
      }
    } else if (key == "COUNT") {
      for (std::size_t i = 1; i < words.size(); ++i) {
        std::size_t c = parse_count(words[i], file, line_no, "COUNT");
        if (c == 0 || c > 1u << 20) throw ParseError(file, line_no, "COUNT must be in [1, 2^20], got " + words[i]);
        counts.push_back(c);
      }
    } else if (key == "WIDTH" || key == "HEIGHT" || key == "POINTS") {
      if (words.size() != 2) throw ParseError(file, line_no, key + " takes one value");
      std::size_t v = parse_count(words[1], file, line_no, key.c_str());
      if (key == "WIDTH") h.width = v;
      if (key == "HEIGHT") h.height = v;
      if (key == "POINTS") {
        h.points = v;
        h.has_points = true;
      }
    } else if (key == "VIEWPOINT") {
      if (words.size() != 8) throw ParseError(file, line_no, "VIEWPOINT takes 7 values (tx ty tz qw qx qy qz)");
      for (int i = 0; i < 7; ++i) {
        char* end = nullptr;
        h.viewpoint[i] = std::strtod(words[i + 1].c_str(), &end);
        if (*end != '\0' || !std::isfinite(h.viewpoint[i])) {
          throw ParseError(file, line_no, "VIEWPOINT value is not a finite number: '" + words[i + 1] + "'");
        }
      }
    } else if (key == "DATA") {
      if (words.size() != 2) throw ParseError(file, line_no, "DATA takes one value (ascii, binary, binary_compressed)");
      h.data = words[1];
      h.data_offset = pos;
      if (h.data != "ascii" && h.data != "binary" && h.data != "binary_compressed") {
        throw ParseError(file, line_no, "unsupported DATA kind '" + h.data + "' (ascii, binary, binary_compressed)");
      }
      break;
    } else {
      throw ParseError(file, line_no, "unknown header line '" + key + "'");
    }
  }
  if (h.data.empty()) throw ParseError(file, line_no, "no DATA line: not a PCD file, or its header is truncated");
  if (h.fields.empty()) throw ParseError(file, 0, "no FIELDS line in the header");
  if (sizes.size() != h.fields.size() || types.size() != h.fields.size()) {
    throw ParseError(file, 0, "FIELDS, SIZE and TYPE must have the same number of entries");
  }
  if (!counts.empty() && counts.size() != h.fields.size()) {
    throw ParseError(file, 0, "COUNT must have one entry per field");
  }
  std::size_t offset = 0;
  for (std::size_t i = 0; i < h.fields.size(); ++i) {
    h.fields[i].size = sizes[i];
    h.fields[i].type = types[i];
    h.fields[i].count = counts.empty() ? 1 : counts[i];
    h.fields[i].offset = offset;
    offset += h.fields[i].size * h.fields[i].count;
    // A 1- or 2-byte float (half precision) is not a PCL type: every value would read as NaN.
    if (h.fields[i].type == 'F' && h.fields[i].size != 4 && h.fields[i].size != 8) {
      throw ParseError(file, std::max(size_line, type_line), "field " + h.fields[i].name + ": TYPE F needs SIZE 4 or 8, got " +
                                                                std::to_string(h.fields[i].size));
    }
  }
  h.record_size = offset;
  if (h.width > 0 && h.height > std::numeric_limits<std::size_t>::max() / h.width) {
    throw ParseError(file, 0, "WIDTH x HEIGHT overflows");
  }
  if (!h.has_points) h.points = h.width * h.height;
  if (h.points != h.width * h.height) {
    throw ParseError(file, 0, "POINTS (" + std::to_string(h.points) + ") differs from WIDTH x HEIGHT (" +
                                  std::to_string(h.width * h.height) + ")");
  }
  return h;
}

int find_field(const Header& h, const std::string& name) {
  for (std::size_t i = 0; i < h.fields.size(); ++i) {
    if (h.fields[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

double read_value(const unsigned char* p, const Field& f) {
  switch (f.type) {
    case 'F':
      if (f.size == 4) { float v; std::memcpy(&v, p, 4); return v; }
      if (f.size == 8) { double v; std::memcpy(&v, p, 8); return v; }
      break;
    case 'I':
      if (f.size == 1) { std::int8_t v; std::memcpy(&v, p, 1); return v; }
      if (f.size == 2) { std::int16_t v; std::memcpy(&v, p, 2); return v; }
      if (f.size == 4) { std::int32_t v; std::memcpy(&v, p, 4); return v; }
      if (f.size == 8) { std::int64_t v; std::memcpy(&v, p, 8); return static_cast<double>(v); }
      break;
    case 'U':
      if (f.size == 1) { std::uint8_t v; std::memcpy(&v, p, 1); return v; }
      if (f.size == 2) { std::uint16_t v; std::memcpy(&v, p, 2); return v; }
      if (f.size == 4) { std::uint32_t v; std::memcpy(&v, p, 4); return v; }
      if (f.size == 8) { std::uint64_t v; std::memcpy(&v, p, 8); return static_cast<double>(v); }
      break;
  }
  return std::numeric_limits<double>::quiet_NaN();
}

// The most LZF output one input byte can give: a 3-byte back reference copies up to 264 bytes.
constexpr std::uint64_t kLzfMaxExpansion = 88;

}  // namespace

PointCloud parse_pcd(std::string_view bytes, const std::string& file, const ResourceLimits& limits) {
  Header h = parse_header(bytes, file);
  const int ix = find_field(h, "x"), iy = find_field(h, "y"), iz = find_field(h, "z");
  if (ix < 0 || iy < 0 || iz < 0) throw ParseError(file, 0, "the fields x, y and z are required");
  for (int i : {ix, iy, iz}) {
    if (h.fields[i].type != 'F') throw ParseError(file, 0, "field " + h.fields[i].name + " must be of TYPE F");
  }
  const int ii = find_field(h, "intensity");

  PointCloud cloud;
  cloud.sensor_origin = Eigen::Vector3d(h.viewpoint[0], h.viewpoint[1], h.viewpoint[2]);
  // Guard the allocation against a header that claims more points than the limit or the file can
  // hold: an ascii point needs at least a digit and a newline (+1: the last needs no newline; a
  // short file then gets the reader's own message with the line), a binary one its record.
  const std::size_t available = bytes.size() - std::min(bytes.size(), h.data_offset);
  std::size_t values_per_record = 0;
  for (const Field& f : h.fields) values_per_record += f.count;
  check_claimed_count(file, 0, "points", h.points, limits.max_cloud_points, h.data == "ascii" ? 2 : 0, available + 1);
  if (h.data == "binary" && h.points > available / std::max<std::size_t>(1, h.record_size)) {
    throw ParseError(file, 0, "truncated: header says " + std::to_string(h.points) + " points of " +
                                  std::to_string(h.record_size) + " bytes, the file holds " +
                                  std::to_string(available) + " bytes of data");
  }

  if (h.data == "ascii") {
    std::size_t pos = h.data_offset;
    std::size_t line_no = static_cast<std::size_t>(std::count(bytes.begin(), bytes.begin() + static_cast<long>(h.data_offset), '\n'));
    cloud.points.reserve(std::min<std::size_t>(h.points, available / 2 + 1));
    while (cloud.points.size() < h.points) {
      if (pos >= bytes.size()) {
        throw ParseError(file, line_no, "truncated: " + std::to_string(cloud.points.size()) + " of " +
                                            std::to_string(h.points) + " points");
      }
      std::size_t eol = bytes.find('\n', pos);
      if (eol == std::string::npos) eol = bytes.size();
      std::string line(bytes.substr(pos, eol - pos));
      pos = eol + 1;
      ++line_no;
      auto words = split(line);
      if (words.empty()) continue;
      if (words.size() != values_per_record) {
        throw ParseError(file, line_no, "expected " + std::to_string(values_per_record) + " values, got " +
                                            std::to_string(words.size()));
      }
      auto value_of = [&](int field) {
        std::size_t index = 0;
        for (int k = 0; k < field; ++k) index += h.fields[k].count;
        const std::string& w = words[index];
        char* end = nullptr;
        double v = std::strtod(w.c_str(), &end);
        if (*end != '\0') throw ParseError(file, line_no, "not a number: '" + w + "'");
        return v;
      };
      cloud.points.emplace_back(static_cast<float>(value_of(ix)), static_cast<float>(value_of(iy)),
                                static_cast<float>(value_of(iz)));
      if (ii >= 0) cloud.intensity.push_back(static_cast<float>(value_of(ii)));
    }
    return cloud;
  }

  const unsigned char* data = reinterpret_cast<const unsigned char*>(bytes.data()) + h.data_offset;
  std::vector<unsigned char> decompressed;
  if (h.data == "binary_compressed") {
    if (available < 8) throw ParseError(file, 0, "truncated: binary_compressed data has no size words");
    std::uint32_t compressed_size = 0, raw_size = 0;
    std::memcpy(&compressed_size, data, 4);
    std::memcpy(&raw_size, data + 4, 4);
    if (compressed_size > available - 8) {
      throw ParseError(file, 0, "truncated: compressed block of " + std::to_string(compressed_size) +
                                    " bytes, the file holds " + std::to_string(available - 8));
    }
    if (h.points > std::numeric_limits<std::uint64_t>::max() / h.record_size) {
      throw ParseError(file, 0, "binary_compressed: POINTS x record size overflows");
    }
    const std::uint64_t expected = static_cast<std::uint64_t>(h.points) * h.record_size;
    if (raw_size != expected) {
      throw ParseError(file, 0, "binary_compressed: uncompressed size " + std::to_string(raw_size) +
                                    " differs from POINTS x record size " + std::to_string(expected));
    }
    if (raw_size > limits.max_decompressed_bytes) {
      throw ParseError(file, 0, "binary_compressed: uncompressed size " + std::to_string(raw_size) +
                                    " bytes is more than the limit max_decompressed_bytes = " +
                                    std::to_string(limits.max_decompressed_bytes));
    }
    if (raw_size > kLzfMaxExpansion * compressed_size) {
      throw ParseError(file, 0, "binary_compressed: " + std::to_string(compressed_size) + " compressed bytes cannot hold " +
                                    std::to_string(raw_size) + " bytes (LZF expands at most " +
                                    std::to_string(kLzfMaxExpansion) + "x)");
    }
    decompressed.resize(raw_size);
    if (raw_size > 0 && lzf_decompress(data + 8, compressed_size, decompressed.data(), raw_size) != raw_size) {
      throw ParseError(file, 0, "binary_compressed: corrupt LZF data");
    }
  }

  cloud.points.resize(h.points);
  if (ii >= 0) cloud.intensity.resize(h.points);
  const bool packed_xyz = h.data == "binary" && h.fields[ix].size == 4 && h.fields[iy].size == 4 &&
                          h.fields[iz].size == 4 && h.fields[iy].offset == h.fields[ix].offset + 4 &&
                          h.fields[iz].offset == h.fields[ix].offset + 8;
  if (packed_xyz && (ii < 0 || (h.fields[ii].type == 'F' && h.fields[ii].size == 4))) {
    // The common layout (float32 x y z [...]): copy records without per-value dispatch.
    const std::size_t x_offset = h.fields[ix].offset;
    for (std::size_t p = 0; p < h.points; ++p) {
      const unsigned char* record = data + p * h.record_size;
      std::memcpy(static_cast<void*>(cloud.points[p].data()), record + x_offset, 12);
      if (ii >= 0) std::memcpy(&cloud.intensity[p], record + h.fields[ii].offset, 4);
    }
    return cloud;
  }
  for (std::size_t p = 0; p < h.points; ++p) {
    // binary is an array of records; binary_compressed stores each field as one contiguous block.
    auto at = [&](int field) -> const unsigned char* {
      const Field& f = h.fields[field];
      if (h.data == "binary") return data + p * h.record_size + f.offset;
      return decompressed.data() + f.offset * h.points + p * f.size * f.count;
    };
    cloud.points[p] = Eigen::Vector3f(static_cast<float>(read_value(at(ix), h.fields[ix])),
                                      static_cast<float>(read_value(at(iy), h.fields[iy])),
                                      static_cast<float>(read_value(at(iz), h.fields[iz])));
    if (ii >= 0) cloud.intensity[p] = static_cast<float>(read_value(at(ii), h.fields[ii]));
  }
  return cloud;
}

PointCloud read_pcd(const std::string& path, const ResourceLimits& limits) {
  const MappedFile file(path, limits);
  return parse_pcd(file.bytes(), path, limits);
}

void write_pcd(const std::string& path, const PointCloud& cloud) {
  if (!cloud.is_consistent()) throw std::runtime_error(path + ": intensity count differs from point count");
  std::ofstream out(path, std::ios::binary);
  if (!out) throw std::runtime_error(path + ": cannot open for writing");
  const bool with_intensity = cloud.has_intensity();
  std::ostringstream header;
  header.precision(17);
  header << "# .PCD v0.7 - Point Cloud Data file format (written by semmap)\n"
         << "VERSION 0.7\n"
         << "FIELDS x y z" << (with_intensity ? " intensity" : "") << "\n"
         << "SIZE 4 4 4" << (with_intensity ? " 4" : "") << "\n"
         << "TYPE F F F" << (with_intensity ? " F" : "") << "\n"
         << "COUNT 1 1 1" << (with_intensity ? " 1" : "") << "\n"
         << "WIDTH " << cloud.size() << "\nHEIGHT 1\n"
         << "VIEWPOINT " << cloud.sensor_origin.x() << " " << cloud.sensor_origin.y() << " "
         << cloud.sensor_origin.z() << " 1 0 0 0\n"
         << "POINTS " << cloud.size() << "\nDATA binary\n";
  out << header.str();
  if (with_intensity) {
    std::vector<float> records(cloud.size() * 4);
    for (std::size_t i = 0; i < cloud.size(); ++i) {
      records[4 * i + 0] = cloud.points[i].x();
      records[4 * i + 1] = cloud.points[i].y();
      records[4 * i + 2] = cloud.points[i].z();
      records[4 * i + 3] = cloud.intensity[i];
    }
    out.write(reinterpret_cast<const char*>(records.data()), static_cast<std::streamsize>(records.size() * sizeof(float)));
  } else {
    out.write(reinterpret_cast<const char*>(cloud.points.data()),
              static_cast<std::streamsize>(cloud.points.size() * sizeof(Eigen::Vector3f)));
  }
  if (!out) throw std::runtime_error(path + ": write failed");
}

}  // namespace semmap
