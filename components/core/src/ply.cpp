#include "semmap/core/ply.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <vector>

#include "semmap/core/bounded_file.hpp"
#include "semmap/core/io_error.hpp"
#include "semmap/core/mapped_file.hpp"

namespace semmap {
namespace {

enum class Format { kAscii, kBinaryLittle, kBinaryBig };

struct Property {
  std::string name;
  int size = 0;           // bytes of the value (or of each list item)
  char kind = 'f';        // f float, i signed, u unsigned
  bool is_list = false;
  int count_size = 0;     // lists: bytes of the item count
  char count_kind = 'u';
};

struct Element {
  std::string name;
  std::size_t count = 0;
  std::size_t line = 0;  // of its header line
  std::vector<Property> properties;
};

bool scalar_type(const std::string& name, int& size, char& kind) {
  static const struct {
    const char* name;
    int size;
    char kind;
  } kTypes[] = {{"char", 1, 'i'},   {"uchar", 1, 'u'},   {"short", 2, 'i'},   {"ushort", 2, 'u'},
                {"int", 4, 'i'},    {"uint", 4, 'u'},    {"float", 4, 'f'},   {"double", 8, 'f'},
                {"int8", 1, 'i'},   {"uint8", 1, 'u'},   {"int16", 2, 'i'},   {"uint16", 2, 'u'},
                {"int32", 4, 'i'},  {"uint32", 4, 'u'},  {"float32", 4, 'f'}, {"float64", 8, 'f'}};
  for (const auto& t : kTypes) {
    if (name == t.name) {
      size = t.size;
      kind = t.kind;
      return true;
    }
  }
  return false;
}

std::vector<std::string> split(std::string_view line) {
  std::vector<std::string> words;
  std::istringstream in{std::string(line)};
  for (std::string w; in >> w;) words.push_back(w);
  return words;
}

double decode(const unsigned char* p, int size, char kind, bool swap) {
  unsigned char b[8];
  std::memcpy(b, p, static_cast<std::size_t>(size));
  if (swap) {
    for (int i = 0; i < size / 2; ++i) std::swap(b[i], b[size - 1 - i]);
  }
  switch (kind) {
    case 'f':
      if (size == 4) { float v; std::memcpy(&v, b, 4); return v; }
      { double v; std::memcpy(&v, b, 8); return v; }
    case 'i':
      if (size == 1) { std::int8_t v; std::memcpy(&v, b, 1); return v; }
      if (size == 2) { std::int16_t v; std::memcpy(&v, b, 2); return v; }
      { std::int32_t v; std::memcpy(&v, b, 4); return v; }
    default:
      if (size == 1) return b[0];
      if (size == 2) { std::uint16_t v; std::memcpy(&v, b, 2); return v; }
      { std::uint32_t v; std::memcpy(&v, b, 4); return v; }
  }
}

bool is_intensity(const std::string& name) {
  return name == "intensity" || name == "scalar_intensity" || name == "reflectance" || name == "scalar_Intensity";
}

// The fewest bytes one row of the element can take: ascii, a digit and a newline (an empty line
// for no properties; a short file then gets the reader's own message with the line); binary, the
// fixed-size values and the list counts.
std::size_t min_row_bytes(const Element& e, bool ascii) {
  if (ascii) return e.properties.empty() ? 1 : 2;
  std::size_t bytes = 0;
  for (const Property& p : e.properties) bytes += static_cast<std::size_t>(p.is_list ? p.count_size : p.size);
  return bytes;
}

}  // namespace

PointCloud parse_ply(std::string_view bytes, const std::string& file, const ResourceLimits& limits) {
  std::size_t pos = 0, line_no = 0;
  auto next_line = [&]() -> std::string_view {
    const std::size_t eol = bytes.find('\n', pos);
    std::string_view line = bytes.substr(pos, (eol == std::string_view::npos ? bytes.size() : eol) - pos);
    pos = eol == std::string_view::npos ? bytes.size() : eol + 1;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    return line;
  };
  if (next_line() != "ply") throw ParseError(file, 1, "not a PLY file (the first line must be 'ply')");
  std::vector<Element> elements;
  bool have_format = false, ended = false;
  Format format = Format::kAscii;
  while (pos < bytes.size()) {
    const std::vector<std::string> w = split(next_line());
    if (w.empty() || w[0] == "comment" || w[0] == "obj_info") continue;
    if (w[0] == "format") {
      if (w.size() != 3 || w[2] != "1.0") throw ParseError(file, line_no, "format line must be 'format <kind> 1.0'");
      if (w[1] == "ascii") format = Format::kAscii;
      else if (w[1] == "binary_little_endian") format = Format::kBinaryLittle;
      else if (w[1] == "binary_big_endian") format = Format::kBinaryBig;
      else throw ParseError(file, line_no, "unknown format '" + w[1] + "'");
      have_format = true;
    } else if (w[0] == "element") {
      if (w.size() != 3) throw ParseError(file, line_no, "element line must be 'element <name> <count>'");
      Element e;
      e.name = w[1];
      e.line = line_no;
      std::size_t used = 0;
      try {
        if (w[2].empty() || w[2][0] == '-') throw std::invalid_argument("negative");
        e.count = std::stoull(w[2], &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != w[2].size()) throw ParseError(file, line_no, "element count is not a non-negative integer: '" + w[2] + "'");
      elements.push_back(e);
    } else if (w[0] == "property") {
      if (elements.empty()) throw ParseError(file, line_no, "property before any element");
      Property p;
      if (w.size() == 5 && w[1] == "list") {
        p.is_list = true;
        if (!scalar_type(w[2], p.count_size, p.count_kind) || p.count_kind == 'f' ||
            !scalar_type(w[3], p.size, p.kind)) {
          throw ParseError(file, line_no, "unknown list property types '" + w[2] + " " + w[3] + "'");
        }
        p.name = w[4];
      } else if (w.size() == 3) {
        if (!scalar_type(w[1], p.size, p.kind)) throw ParseError(file, line_no, "unknown property type '" + w[1] + "'");
        p.name = w[2];
      } else {
        throw ParseError(file, line_no, "property line must be 'property <type> <name>' or a list property");
      }
      elements.back().properties.push_back(p);
    } else if (w[0] == "end_header") {
      ended = true;
      break;
    } else {
      throw ParseError(file, line_no, "unknown header line '" + w[0] + "'");
    }
  }
  if (!ended) throw ParseError(file, line_no, "no end_header line: the header is truncated");
  if (!have_format) throw ParseError(file, 0, "no format line in the header");

  PointCloud cloud;
  const bool swap = (format == Format::kBinaryBig) == (std::endian::native == std::endian::little);
  for (const Element& e : elements) {
    const bool is_vertex = e.name == "vertex";
    int ix = -1, iy = -1, iz = -1, ii = -1;
    std::size_t fixed_size = 0;
    bool has_list = false;
    for (std::size_t k = 0; k < e.properties.size(); ++k) {
      const Property& p = e.properties[k];
      if (p.name == "x") ix = static_cast<int>(k);
      if (p.name == "y") iy = static_cast<int>(k);
      if (p.name == "z") iz = static_cast<int>(k);
      if (is_intensity(p.name) && ii < 0) ii = static_cast<int>(k);
      has_list |= p.is_list;
      fixed_size += static_cast<std::size_t>(p.size);
    }
    if (is_vertex) {
      if (ix < 0 || iy < 0 || iz < 0) throw ParseError(file, 0, "the vertex element has no x, y and z properties");
      for (int k : {ix, iy, iz}) {
        if (e.properties[static_cast<std::size_t>(k)].is_list) throw ParseError(file, 0, "x, y and z must not be lists");
      }
      if (!has_list && format != Format::kAscii && e.count > (bytes.size() - pos) / std::max<std::size_t>(1, fixed_size)) {
        throw ParseError(file, 0, "truncated: " + std::to_string(e.count) + " vertices of " + std::to_string(fixed_size) +
                                      " bytes, the file holds " + std::to_string(bytes.size() - pos) + " bytes of data");
      }
      cloud.points.reserve(std::min<std::size_t>(e.count, bytes.size()));
      if (ii >= 0) cloud.intensity.reserve(std::min<std::size_t>(e.count, bytes.size()));
    }
    // Checked against the limit and the bytes left before the loop: a 200-byte file must not
    // claim 2^62 rows. (+1: the last ascii row needs no newline.)
    const bool ascii = format == Format::kAscii;
    const std::size_t row_bytes = min_row_bytes(e, ascii);
    check_claimed_count(file, e.line, ("rows of element " + e.name).c_str(), e.count,
                        is_vertex ? limits.max_cloud_points : limits.max_elements, row_bytes,
                        bytes.size() - pos + (ascii ? 1 : 0));
    if (row_bytes == 0) continue;  // binary rows of no properties: nothing to read
    std::vector<double> values(e.properties.size());
    for (std::size_t n = 0; n < e.count; ++n) {
      if (format == Format::kAscii) {
        if (pos >= bytes.size()) {
          throw ParseError(file, line_no, "truncated: element " + e.name + " has " + std::to_string(n) + " of " +
                                              std::to_string(e.count) + " rows");
        }
        const std::vector<std::string> w = split(next_line());
        std::size_t t = 0;
        auto number = [&](const std::string& word) {
          char* end = nullptr;
          const double v = std::strtod(word.c_str(), &end);
          if (*end != '\0') throw ParseError(file, line_no, "not a number: '" + word + "'");
          return v;
        };
        for (std::size_t k = 0; k < e.properties.size(); ++k) {
          if (t >= w.size()) throw ParseError(file, line_no, "too few values for element " + e.name);
          if (e.properties[k].is_list) {
            const double items = number(w[t++]);
            if (items < 0 || items > static_cast<double>(w.size() - t)) throw ParseError(file, line_no, "bad list length");
            t += static_cast<std::size_t>(items);
          } else {
            values[k] = number(w[t++]);
          }
        }
        if (t != w.size()) throw ParseError(file, line_no, "too many values for element " + e.name);
      } else {
        for (std::size_t k = 0; k < e.properties.size(); ++k) {
          const Property& p = e.properties[k];
          auto need = [&](std::size_t bytes_needed) {
            if (bytes_needed > bytes.size() - pos) {
              throw ParseError(file, 0, "truncated: element " + e.name + " ends after " + std::to_string(n) + " of " +
                                            std::to_string(e.count) + " records");
            }
          };
          const auto* at = reinterpret_cast<const unsigned char*>(bytes.data()) + pos;
          if (p.is_list) {
            need(static_cast<std::size_t>(p.count_size));
            const double items = decode(at, p.count_size, p.count_kind, swap);
            pos += static_cast<std::size_t>(p.count_size);
            if (items < 0) throw ParseError(file, 0, "negative list length in element " + e.name);
            need(static_cast<std::size_t>(items) * static_cast<std::size_t>(p.size));
            pos += static_cast<std::size_t>(items) * static_cast<std::size_t>(p.size);
          } else {
            need(static_cast<std::size_t>(p.size));
            values[k] = decode(at, p.size, p.kind, swap);
            pos += static_cast<std::size_t>(p.size);
          }
        }
      }
      if (is_vertex) {
        cloud.points.emplace_back(static_cast<float>(values[static_cast<std::size_t>(ix)]),
                                  static_cast<float>(values[static_cast<std::size_t>(iy)]),
                                  static_cast<float>(values[static_cast<std::size_t>(iz)]));
        if (ii >= 0) cloud.intensity.push_back(static_cast<float>(values[static_cast<std::size_t>(ii)]));
      }
    }
    if (is_vertex) return cloud;  // later elements (faces, ...) are not needed
  }
  throw ParseError(file, 0, "no vertex element");
}

PointCloud read_ply(const std::string& path, const ResourceLimits& limits) {
  const MappedFile file(path, limits);
  return parse_ply(file.bytes(), path, limits);
}

void write_ply(const std::string& path, const PointCloud& cloud) {
  if (!cloud.is_consistent()) throw std::runtime_error(path + ": intensity count differs from point count");
  static_assert(std::endian::native == std::endian::little, "the writer assumes a little-endian host");
  std::ofstream out(path, std::ios::binary);
  if (!out) throw std::runtime_error(path + ": cannot open for writing");
  const bool with_intensity = cloud.has_intensity();
  out << "ply\nformat binary_little_endian 1.0\ncomment written by semmap\nelement vertex " << cloud.size()
      << "\nproperty float x\nproperty float y\nproperty float z\n"
      << (with_intensity ? "property float intensity\n" : "") << "end_header\n";
  std::vector<float> records;
  records.reserve(cloud.size() * (with_intensity ? 4 : 3));
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    records.insert(records.end(), {cloud.points[i].x(), cloud.points[i].y(), cloud.points[i].z()});
    if (with_intensity) records.push_back(cloud.intensity[i]);
  }
  out.write(reinterpret_cast<const char*>(records.data()), static_cast<std::streamsize>(records.size() * sizeof(float)));
  if (!out) throw std::runtime_error(path + ": write failed");
}

}  // namespace semmap
