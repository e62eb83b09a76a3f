#include "semmap/core/people_tracks.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <stdexcept>
#include <string_view>
#include <system_error>
#include <utility>

#include "semmap/core/bounded_file.hpp"
#include "semmap/core/io_error.hpp"
#include "semmap/core/text_fields.hpp"

namespace semmap {
namespace {

using text::for_each_line;
using text::is_blank;
using text::parse_finite;
using text::split_commas;
using text::trim;

constexpr double kMaxExactInteger = 9007199254740992.0;  // 2^53: above it a double skips integers

bool parse_integer(std::string_view word, std::int64_t& value) {
  const char* end = word.data() + word.size();
  const auto [ptr, ec] = std::from_chars(word.data(), end, value);
  return ec == std::errc() && ptr == end;
}

std::string quoted(std::string_view word) { return "'" + std::string(word) + "'"; }

void append_number(std::string& out, double value) {
  char buffer[32];
  const auto [ptr, ec] = std::to_chars(buffer, buffer + sizeof(buffer), value);  // shortest exact form
  out.append(buffer, ec == std::errc() ? ptr : buffer);
}

void check_row_limit(const std::vector<PersonObservation>& observations, const ResourceLimits& limits,
                     const std::string& file, std::size_t line_no) {
  if (observations.size() >= limits.max_elements) {
    throw ParseError(file, line_no, "more than the limit max_elements = " + std::to_string(limits.max_elements) +
                                        " observations");
  }
}

constexpr const char* kThorColumns[6] = {"t", "id", "x", "y", "speed", "heading"};
constexpr const char* kThorHeader = "t,id,x,y,speed,heading";

}  // namespace

std::vector<PersonObservation> parse_thor_csv(const std::string& text, const std::string& file,
                                              const ResourceLimits& limits) {
  std::vector<PersonObservation> observations;
  bool first = true;
  std::vector<std::string_view> fields;
  for_each_line(text, [&](std::string_view line, std::size_t line_no) {
    fields = split_commas(line);
    double value = 0.0;
    // A first line that does not start with a number can only be the header.
    if (std::exchange(first, false) && !parse_finite(fields[0], value)) {
      bool header = fields.size() == 6;
      for (std::size_t i = 0; header && i < 6; ++i) header = fields[i] == kThorColumns[i];
      if (!header) {
        throw ParseError(file, line_no, std::string("expected the header '") + kThorHeader + "' or 6 numbers, got " +
                                            quoted(line));
      }
      return;
    }
    if (fields.size() != 6) {
      throw ParseError(file, line_no, std::string("expected 6 comma-separated values (") + kThorHeader + "), got " +
                                          std::to_string(fields.size()));
    }
    double v[6] = {};
    for (int i : {0, 2, 3, 4, 5}) {
      if (!parse_finite(fields[i], v[i])) {
        throw ParseError(file, line_no, std::string(kThorColumns[i]) + " is not a finite number: " + quoted(fields[i]));
      }
    }
    check_row_limit(observations, limits, file, line_no);
    PersonObservation o;
    if (!parse_integer(fields[1], o.person_id)) throw ParseError(file, line_no, "id is not an integer: " + quoted(fields[1]));
    if (v[4] < 0.0) throw ParseError(file, line_no, "speed is negative: " + quoted(fields[4]));
    o.stamp_s = v[0];
    o.x_m = v[2];
    o.y_m = v[3];
    o.speed_mps = v[4];
    o.heading_rad = v[5];
    observations.push_back(o);
  });
  return observations;
}

std::vector<PersonObservation> read_thor_csv(const std::string& path, const ResourceLimits& limits) {
  return parse_thor_csv(read_bounded_file(path, limits), path, limits);
}

void write_thor_csv(const std::string& path, const std::vector<PersonObservation>& observations) {
  std::string out = std::string(kThorHeader) + "\n";
  for (const PersonObservation& o : observations) {
    if (!std::isfinite(o.stamp_s) || !std::isfinite(o.x_m) || !std::isfinite(o.y_m) || !std::isfinite(o.speed_mps) ||
        !std::isfinite(o.heading_rad) || o.speed_mps < 0.0) {
      throw std::invalid_argument("write_thor_csv: an observation of person " + std::to_string(o.person_id) +
                                  " has a non-finite value or a negative speed");
    }
    append_number(out, o.stamp_s);
    out += ',' + std::to_string(o.person_id) + ',';
    append_number(out, o.x_m);
    out += ',';
    append_number(out, o.y_m);
    out += ',';
    append_number(out, o.speed_mps);
    out += ',';
    append_number(out, o.heading_rad);
    out += '\n';
  }
  std::ofstream file(path, std::ios::binary);
  if (!file) throw std::runtime_error(path + ": cannot open for writing");
  file << out;
  if (!file) throw std::runtime_error(path + ": write failed");
}

std::vector<PersonObservation> parse_eth_obsmat(const std::string& text, const std::string& file, double video_fps,
                                                const ResourceLimits& limits) {
  if (!std::isfinite(video_fps) || video_fps <= 0.0) {
    throw std::invalid_argument("parse_eth_obsmat: video_fps must be positive and finite, got " +
                                std::to_string(video_fps));
  }
  static constexpr const char* kColumns[8] = {"frame", "id", "x", "z", "y", "vx", "vz", "vy"};
  std::vector<PersonObservation> observations;
  std::vector<std::string_view> words;
  for_each_line(text, [&](std::string_view line, std::size_t line_no) {
    words.clear();
    for (std::size_t i = 0; i < line.size();) {
      while (i < line.size() && is_blank(line[i])) ++i;
      const std::size_t begin = i;
      while (i < line.size() && !is_blank(line[i])) ++i;
      if (i > begin) words.push_back(line.substr(begin, i - begin));
    }
    if (words.size() != 8) {
      throw ParseError(file, line_no, "expected 8 values (frame id x z y vx vz vy), got " + std::to_string(words.size()));
    }
    double v[8];
    for (int i = 0; i < 8; ++i) {
      if (!parse_finite(words[i], v[i])) {
        throw ParseError(file, line_no, std::string(kColumns[i]) + " is not a finite number: " + quoted(words[i]));
      }
    }
    // Frame and id are integers written as floats ("7.8000000e+02").
    if (v[0] < 0.0 || v[0] > kMaxExactInteger || std::floor(v[0]) != v[0]) {
      throw ParseError(file, line_no, "frame is not a non-negative integer: " + quoted(words[0]));
    }
    if (std::abs(v[1]) > kMaxExactInteger || std::floor(v[1]) != v[1]) {
      throw ParseError(file, line_no, "id is not an integer: " + quoted(words[1]));
    }
    check_row_limit(observations, limits, file, line_no);
    PersonObservation o;
    o.stamp_s = v[0] / video_fps;
    o.person_id = static_cast<std::int64_t>(v[1]);
    o.x_m = v[2];
    o.y_m = v[4];
    o.speed_mps = std::hypot(v[5], v[7]);
    o.heading_rad = std::atan2(v[7], v[5]);
    if (!std::isfinite(o.speed_mps) || !std::isfinite(o.stamp_s)) {
      throw ParseError(file, line_no, "the speed hypot(vx, vy) or the stamp frame / fps overflows");
    }
    observations.push_back(o);
  });
  return observations;
}

std::vector<PersonObservation> read_eth_obsmat(const std::string& path, double video_fps, const ResourceLimits& limits) {
  return parse_eth_obsmat(read_bounded_file(path, limits), path, video_fps, limits);
}

}  // namespace semmap
