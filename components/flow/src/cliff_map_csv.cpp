#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <stdexcept>
#include <string_view>
#include <system_error>
#include <utility>

#include "semmap/core/text_fields.hpp"
#include "semmap/core/bounded_file.hpp"
#include "semmap/core/io_error.hpp"
#include "semmap/flow/cliff_map.hpp"

namespace semmap::flow {

const CliffComponent* CliffLocation::strongest() const {
  const CliffComponent* best = nullptr;
  for (const CliffComponent& c : components) {
    if (best == nullptr || c.weight > best->weight) best = &c;
  }
  return best;
}

std::size_t CliffMap::component_count() const {
  std::size_t n = 0;
  for (const CliffLocation& l : locations) n += l.components.size();
  return n;
}

namespace {

using text::parse_finite;
using text::trim;

constexpr const char* kColumns[11] = {"x",    "y",    "theta", "rho", "cov1",         "cov2",
                                      "cov3", "cov4", "w",     "motion_ratio", "observation_ratio"};

std::string quoted(std::string_view word) { return "'" + std::string(word) + "'"; }

void append_number(std::string& out, double value) {
  char buffer[32];
  const auto [ptr, ec] = std::to_chars(buffer, buffer + sizeof(buffer), value);  // shortest exact form
  out.append(buffer, ec == std::errc() ? ptr : buffer);
}

// Smallest positive gap between sorted distinct values (0 when there is none).
double smallest_step(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  double step = 0.0;
  for (std::size_t i = 1; i < values.size(); ++i) {
    const double gap = values[i] - values[i - 1];
    if (gap > 1e-9 && (step == 0.0 || gap < step)) step = gap;
  }
  return step;
}

}  // namespace

CliffMap parse_cliff_csv(const std::string& text, const std::string& file) {
  CliffMap map;
  std::map<std::pair<double, double>, std::size_t> index_of;  // (x, y) -> location
  std::map<std::size_t, std::size_t> first_line_of;           // location -> its first line
  const std::string_view all(text);
  std::size_t line_no = 0;
  bool first = true;
  std::vector<std::string_view> fields;
  for (std::size_t begin = 0; begin < all.size();) {
    std::size_t end = all.find('\n', begin);
    if (end == std::string_view::npos) end = all.size();
    ++line_no;
    const std::string_view line = trim(all.substr(begin, end - begin));
    begin = end + 1;
    if (line.empty()) continue;
    fields.clear();
    for (std::size_t from = 0;;) {
      const std::size_t comma = line.find(',', from);
      fields.push_back(trim(line.substr(from, comma == std::string_view::npos ? std::string_view::npos : comma - from)));
      if (comma == std::string_view::npos) break;
      from = comma + 1;
    }
    double v[11] = {};
    if (std::exchange(first, false) && !parse_finite(fields[0], v[0])) {
      bool header = fields.size() == 11;
      for (std::size_t i = 0; header && i < 11; ++i) header = fields[i] == kColumns[i];
      if (!header) {
        throw ParseError(file, line_no, std::string("expected the header '") + kCliffCsvHeader + "' or 11 numbers, got " +
                                            quoted(line));
      }
      continue;
    }
    if (fields.size() != 11) {
      throw ParseError(file, line_no, std::string("expected 11 comma-separated values (") + kCliffCsvHeader + "), got " +
                                          std::to_string(fields.size()));
    }
    for (std::size_t i = 0; i < 11; ++i) {
      if (!parse_finite(fields[i], v[i])) {
        throw ParseError(file, line_no, std::string(kColumns[i]) + " is not a finite number: " + quoted(fields[i]));
      }
    }
    for (std::size_t i : {8u, 9u, 10u}) {
      if (v[i] < -1e-9 || v[i] > 1.0 + 1e-9) {  // rounding in other writers' sums is not an error
        throw ParseError(file, line_no, std::string(kColumns[i]) + " must be in [0, 1], got " + quoted(fields[i]));
      }
    }
    if (v[3] < 0.0) throw ParseError(file, line_no, "rho (the mean speed) is negative: " + quoted(fields[3]));
    if (!(v[4] > 0.0) || !(v[7] > 0.0)) {
      throw ParseError(file, line_no, "the covariance's diagonal (cov1, cov4) must be positive, got " + quoted(fields[4]) +
                                          ", " + quoted(fields[7]));
    }
    if (std::abs(v[5] - v[6]) > 1e-9 * std::max({1.0, std::abs(v[5]), std::abs(v[6])})) {
      throw ParseError(file, line_no, "the covariance is not symmetric: cov2 " + quoted(fields[5]) + " != cov3 " +
                                          quoted(fields[6]));
    }
    const auto key = std::make_pair(v[0], v[1]);
    auto [it, inserted] = index_of.emplace(key, map.locations.size());
    if (inserted) {
      CliffLocation location;
      location.position_m = {v[0], v[1]};
      location.q = v[9];
      location.p = v[10];
      map.locations.push_back(location);
      first_line_of[it->second] = line_no;
    }
    CliffLocation& location = map.locations[it->second];
    if (location.q != v[9] || location.p != v[10]) {
      throw ParseError(file, line_no, "motion_ratio and observation_ratio differ from line " +
                                          std::to_string(first_line_of[it->second]) + " of the same location (" +
                                          std::string(fields[0]) + ", " + std::string(fields[1]) + ")");
    }
    CliffComponent c;
    c.heading_rad = v[2];
    c.speed_mps = v[3];
    c.covariance << v[4], v[5], v[6], v[7];
    c.weight = v[8];
    location.components.push_back(c);
  }
  std::vector<double> xs, ys;
  for (CliffLocation& location : map.locations) {
    std::stable_sort(location.components.begin(), location.components.end(),
                     [](const CliffComponent& a, const CliffComponent& b) { return a.weight > b.weight; });
    xs.push_back(location.position_m.x());
    ys.push_back(location.position_m.y());
  }
  const double step_x = smallest_step(xs), step_y = smallest_step(ys);
  map.grid_m = step_x == 0.0 ? step_y : (step_y == 0.0 ? step_x : std::min(step_x, step_y));
  return map;
}

CliffMap read_cliff_csv(const std::string& path, const ResourceLimits& limits) {
  return parse_cliff_csv(read_bounded_file(path, limits), path);
}

std::string format_cliff_csv(const CliffMap& map, bool with_header) {
  std::string out;
  if (with_header) out += std::string(kCliffCsvHeader) + "\n";
  for (const CliffLocation& location : map.locations) {
    for (const CliffComponent& c : location.components) {
      const double values[11] = {location.position_m.x(), location.position_m.y(), c.heading_rad, c.speed_mps,
                                 c.covariance(0, 0),      c.covariance(0, 1),      c.covariance(1, 0),
                                 c.covariance(1, 1),      c.weight,                location.q,
                                 location.p};
      for (int i = 0; i < 11; ++i) {
        if (i > 0) out += ',';
        append_number(out, values[i]);
      }
      out += '\n';
    }
  }
  return out;
}

void write_cliff_csv(const std::string& path, const CliffMap& map, bool with_header) {
  const std::string text = format_cliff_csv(map, with_header);
  std::ofstream out(path, std::ios::binary);
  if (!out) throw std::runtime_error(path + ": cannot open for writing");
  out << text;
  if (!out) throw std::runtime_error(path + ": write failed");
}

}  // namespace semmap::flow
