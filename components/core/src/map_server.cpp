#include "semmap/core/map_server.hpp"

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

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


#include "semmap/core/bounded_file.hpp"
#include "semmap/core/io_error.hpp"
#include "semmap/core/mapped_file.hpp"

namespace semmap {
namespace {

namespace fs = std::filesystem;

// ---------------------------------------------------------------- YAML

std::size_t line_of(const YAML::Node& node) {
  const YAML::Mark mark = node.Mark();
  return mark.is_null() ? 0 : static_cast<std::size_t>(mark.line) + 1;
}

// Counts the documents of a YAML text that hold something, stopping at two, without building
// them. YAML::LoadAll (yaml-cpp 0.7) loops for ever on some malformed inputs: a 117-byte
// ",,,,[[[[..." appended documents until memory ran out (found by fuzzing:
// tests/fuzz/corpus/map_yaml). Like LoadAll, an empty document ends the count.
class DocumentCounter : public YAML::EventHandler {
 public:
  void OnDocumentStart(const YAML::Mark&) override { content = false; }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t) override { saw(mark); }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t, const std::string&) override { saw(mark); }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    saw(mark);
  }
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    saw(mark);
  }
  void OnMapEnd() override {}

  YAML::Mark start;  // where the document's root begins
  bool content = false;

 private:
  void saw(const YAML::Mark& mark) {
    if (!content) start = mark;
    content = true;
  }
};

struct DocumentCount {
  std::size_t documents = 0;  // 0, 1 or 2 (two or more)
  std::size_t second_line = 0;
};

DocumentCount count_documents(const std::string& text) {
  std::istringstream in(text);
  YAML::Parser parser(in);
  DocumentCounter counter;
  DocumentCount count;
  while (count.documents < 2 && parser.HandleNextDocument(counter) && counter.content) {
    if (++count.documents == 2) count.second_line = static_cast<std::size_t>(counter.start.line) + 1;
  }
  return count;
}

std::string describe(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "nothing";
  if (node.IsScalar()) return "'" + node.Scalar() + "'";
  if (node.IsSequence()) return "a list";
  return "a mapping";
}

constexpr std::array<const char*, 7> kKnownKeys = {"image",           "resolution",  "origin", "negate",
                                                   "occupied_thresh", "free_thresh", "mode"};

std::string known_keys_list() {
  std::string list;
  for (const char* key : kKnownKeys) list += std::string(list.empty() ? "" : " ") + key;
  return list;
}

// A finite number, written as YAML scalars of numbers are ("0.05", "-15", "1e-3", "+2").
double to_number(const YAML::Node& value, const std::string& what, const std::string& file, std::size_t line) {
  if (!value.IsScalar()) throw ParseError(file, line, what + ": expected a number, got " + describe(value));
  const std::string& text = value.Scalar();
  const char* begin = text.data();
  const char* end = text.data() + text.size();
  if (begin != end && *begin == '+') ++begin;
  double result = 0;
  const auto [ptr, ec] = std::from_chars(begin, end, result);
  if (ec != std::errc() || ptr != end || begin == end || !std::isfinite(result)) {
    throw ParseError(file, line, what + ": expected a finite number, got " + describe(value));
  }
  return result;
}

std::string format_number(double value) {
  // Shortest text that reads back as exactly this double.
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  return std::string(buffer, result.ptr);
}

}  // namespace

// ---------------------------------------------------------------- pixels -> cells

OccupancyGrid to_occupancy_grid(const MapImage& image, const MapMetadata& metadata) {
  if (image.width <= 0 || image.height <= 0 || image.channels < 1 || image.channels > 4 || image.maxval <= 0 ||
      image.samples.size() != static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height) *
                                  static_cast<std::size_t>(image.channels)) {
    throw std::invalid_argument("to_occupancy_grid: image size, channels, maxval and sample count do not agree");
  }
  OccupancyGrid grid;
  grid.width = image.width;
  grid.height = image.height;
  grid.resolution_m = metadata.resolution_m;
  grid.origin_x_m = metadata.origin_x_m;
  grid.origin_y_m = metadata.origin_y_m;
  grid.origin_yaw_rad = metadata.origin_yaw_rad;
  grid.cells.resize(static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height));

  const int c = image.channels;
  const bool has_alpha = c == 2 || c == 4;
  const double full = image.maxval;
  const double occ_th = metadata.occupied_thresh, free_th = metadata.free_thresh;
  for (int row = 0; row < image.height; ++row) {
    const std::uint16_t* s = image.samples.data() + static_cast<std::size_t>(row) * image.width * c;
    std::int8_t* out = grid.cells.data() + grid.index(0, image.height - 1 - row);  // image top = highest y
    for (int col = 0; col < image.width; ++col, s += c) {
      // Grey counts as R = G = B, as map_server's image library sees it.
      const double colour_sum = c >= 3 ? static_cast<double>(s[0]) + s[1] + s[2] : 3.0 * s[0];
      const double alpha = has_alpha ? s[c - 1] : full;
      std::int8_t cell = OccupancyGrid::kUnknown;
      if (metadata.mode == MapMode::kRaw) {
        const double value = std::round(colour_sum / 3.0 / full * 255.0);
        if (value >= 0 && value <= 100) cell = static_cast<std::int8_t>(value);
      } else {
        // map_server averages alpha in with the colours in trinary mode (kept for compatibility).
        const double v = metadata.mode == MapMode::kTrinary && has_alpha ? (colour_sum + alpha) / 4.0 : colour_sum / 3.0;
        const double p = metadata.negate ? v / full : (full - v) / full;
        if (metadata.mode == MapMode::kScale && alpha < full) {
          cell = OccupancyGrid::kUnknown;
        } else if (p > occ_th) {
          cell = OccupancyGrid::kOccupied;
        } else if (p < free_th) {
          cell = OccupancyGrid::kFree;
        } else if (metadata.mode == MapMode::kScale) {
          cell = static_cast<std::int8_t>(std::rint((p - free_th) / (occ_th - free_th) * 100.0));
        }
      }
      out[col] = cell;
    }
  }
  return grid;
}

// ---------------------------------------------------------------- YAML

MapMetadata parse_map_metadata(const std::string& text, const std::string& file) {
  YAML::Node root;
  try {
    const DocumentCount count = count_documents(text);
    if (count.documents == 0) throw ParseError(file, 1, "empty: expected a mapping with the keys " + known_keys_list());
    if (count.documents > 1) throw ParseError(file, count.second_line, "more than one YAML document");
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ParseError(file, e.mark.is_null() ? 0 : static_cast<std::size_t>(e.mark.line) + 1, "not valid YAML: " + e.msg);
  }
  const std::size_t root_line = std::max<std::size_t>(1, line_of(root));
  if (!root.IsMap()) throw ParseError(file, root_line, "expected a mapping of keys to values, got " + describe(root));

  struct Entry {
    YAML::Node value;
    std::size_t line = 0;
  };
  std::map<std::string, Entry> entries;
  for (const auto& item : root) {
    const std::size_t line = line_of(item.first);
    if (!item.first.IsScalar()) throw ParseError(file, line, "a key must be a name, got " + describe(item.first));
    const std::string& key = item.first.Scalar();
    bool known = false;
    for (const char* k : kKnownKeys) known = known || key == k;
    if (!known) throw ParseError(file, line, "unknown key '" + key + "' (expected one of: " + known_keys_list() + ")");
    if (entries.count(key)) throw ParseError(file, line, "duplicate key '" + key + "'");
    entries[key] = Entry{item.second, line};
  }
  auto required = [&](const std::string& key, const std::string& what) -> const Entry& {
    const auto found = entries.find(key);
    if (found == entries.end()) throw ParseError(file, root_line, "missing required key '" + key + "' (" + what + ")");
    return found->second;
  };

  MapMetadata md;
  {
    const Entry& image = required("image", "the image file");
    if (!image.value.IsScalar() || image.value.Scalar().empty() ||
        image.value.Scalar().find('\0') != std::string::npos) {
      throw ParseError(file, image.line, "image: expected a file name, got " + describe(image.value));
    }
    const fs::path path(image.value.Scalar());
    const fs::path folder = fs::path(file).parent_path();
    md.image_path = path.is_absolute() || folder.empty() ? path.string() : (folder / path).string();
    md.image_line = image.line;
  }
  {
    const Entry& resolution = required("resolution", "m per pixel");
    md.resolution_m = to_number(resolution.value, "resolution", file, resolution.line);
    if (md.resolution_m <= 0) {
      throw ParseError(file, resolution.line, "resolution must be > 0 m, got " + describe(resolution.value));
    }
  }
  {
    const Entry& origin = required("origin", "[x_m, y_m, yaw_rad]");
    if (!origin.value.IsSequence() || origin.value.size() != 3) {
      throw ParseError(file, origin.line, "origin must be a list of 3 numbers [x_m, y_m, yaw_rad], got " +
                                              (origin.value.IsSequence() ? "a list of " + std::to_string(origin.value.size())
                                                                         : describe(origin.value)));
    }
    double xyz[3];
    for (std::size_t i = 0; i < 3; ++i) {
      const YAML::Node element = origin.value[i];
      const std::size_t line = line_of(element) > 0 ? line_of(element) : origin.line;
      xyz[i] = to_number(element, "origin[" + std::to_string(i) + "]", file, line);
    }
    md.origin_x_m = xyz[0];
    md.origin_y_m = xyz[1];
    md.origin_yaw_rad = xyz[2];
  }
  {
    const Entry& negate = required("negate", "0 or 1");
    const std::string text_value = negate.value.IsScalar() ? negate.value.Scalar() : std::string();
    if (text_value == "0" || text_value == "false") {
      md.negate = false;
    } else if (text_value == "1" || text_value == "true") {
      md.negate = true;
    } else {
      throw ParseError(file, negate.line, "negate: expected 0 or 1 (or false / true), got " + describe(negate.value));
    }
  }
  const Entry& occupied = required("occupied_thresh", "a probability in [0, 1]");
  const Entry& free = required("free_thresh", "a probability in [0, 1]");
  md.occupied_thresh = to_number(occupied.value, "occupied_thresh", file, occupied.line);
  md.free_thresh = to_number(free.value, "free_thresh", file, free.line);
  if (md.occupied_thresh < 0 || md.occupied_thresh > 1) {
    throw ParseError(file, occupied.line, "occupied_thresh must be in [0, 1], got " + describe(occupied.value));
  }
  if (md.free_thresh < 0 || md.free_thresh > 1) {
    throw ParseError(file, free.line, "free_thresh must be in [0, 1], got " + describe(free.value));
  }
  if (md.free_thresh >= md.occupied_thresh) {
    throw ParseError(file, free.line, "free_thresh (" + free.value.Scalar() + ") must be < occupied_thresh (" +
                                          occupied.value.Scalar() + ")");
  }
  if (const auto mode = entries.find("mode"); mode != entries.end()) {
    const std::string text_value = mode->second.value.IsScalar() ? mode->second.value.Scalar() : std::string();
    if (text_value == "trinary") {
      md.mode = MapMode::kTrinary;
    } else if (text_value == "scale") {
      md.mode = MapMode::kScale;
    } else if (text_value == "raw") {
      md.mode = MapMode::kRaw;
    } else {
      throw ParseError(file, mode->second.line, "mode: expected trinary, scale or raw, got " + describe(mode->second.value));
    }
  }
  return md;
}

OccupancyGrid parse_map_server_yaml(const std::string& text, const std::string& yaml_path, const ResourceLimits& limits) {
  const MapMetadata md = parse_map_metadata(text, yaml_path);
  std::error_code error;
  const fs::file_status status = fs::status(md.image_path, error);
  if (error || !fs::exists(status)) {
    throw ParseError(yaml_path, md.image_line, "image '" + md.image_path + "' does not exist");
  }
  if (!fs::is_regular_file(status)) {
    throw ParseError(yaml_path, md.image_line, "image '" + md.image_path + "' is not a regular file");
  }
  return to_occupancy_grid(read_map_image(md.image_path, limits), md);
}

OccupancyGrid read_map_server_yaml(const std::string& yaml_path, const ResourceLimits& limits) {
  return parse_map_server_yaml(read_bounded_file(yaml_path, limits), yaml_path, limits);
}

// ---------------------------------------------------------------- writer

void write_map_server(const std::string& yaml_path, const OccupancyGrid& grid) {
  if (const auto error = grid.Validate()) {
    throw std::invalid_argument("write_map_server: grid." + error->field + " " + error->rule);
  }
  if (grid.width == 0 || grid.height == 0) throw std::invalid_argument("write_map_server: the grid is empty");
  const fs::path image_path = fs::path(yaml_path).replace_extension(".pgm");
  const std::string image_name = image_path.filename().string();

  {
    std::ofstream out(image_path, std::ios::binary);
    if (!out) throw std::runtime_error(image_path.string() + ": cannot open for writing");
    char header[128];
    std::snprintf(header, sizeof(header), "P5\n# CREATOR: semmap write_map_server %.3f m/pix\n%d %d\n255\n",
                  grid.resolution_m, grid.width, grid.height);
    out << header;
    std::vector<char> row(static_cast<std::size_t>(grid.width));
    for (int y = grid.height - 1; y >= 0; --y) {  // image top = highest y
      for (int x = 0; x < grid.width; ++x) {
        // map_saver's thresholds (percent): <= 25 free, >= 65 occupied, else unknown.
        const int cell = grid.at(x, y);
        const unsigned char value = cell < 0 ? 205 : cell <= 25 ? 254 : cell >= 65 ? 0 : 205;
        row[static_cast<std::size_t>(x)] = static_cast<char>(value);
      }
      out.write(row.data(), static_cast<std::streamsize>(row.size()));
    }
    if (!out) throw std::runtime_error(image_path.string() + ": write failed");
  }

  std::ofstream out(yaml_path);
  if (!out) throw std::runtime_error(yaml_path + ": cannot open for writing");
  std::string quoted = "\"";
  for (char ch : image_name) {
    if (ch == '"' || ch == '\\') quoted += '\\';
    quoted += ch;
  }
  quoted += '"';
  out << "image: " << quoted << "\n"
      << "resolution: " << format_number(grid.resolution_m) << "\n"
      << "origin: [" << format_number(grid.origin_x_m) << ", " << format_number(grid.origin_y_m) << ", "
      << format_number(grid.origin_yaw_rad) << "]\n"
      << "negate: 0\n"
      << "occupied_thresh: 0.65\n"
      << "free_thresh: 0.196\n"
      << "mode: trinary\n";
  if (!out) throw std::runtime_error(yaml_path + ": write failed");
}

}  // namespace semmap