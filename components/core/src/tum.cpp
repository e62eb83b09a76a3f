#include "semmap/core/tum.hpp"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "semmap/core/bounded_file.hpp"
#include "semmap/core/io_error.hpp"

namespace semmap {
namespace {

// Seconds as text -> integer nanoseconds, exactly for plain decimals ("1700000000.123456789"):
// a double holds only ~16 significant digits, too few for epoch seconds with nanoseconds.
bool parse_stamp_ns(const std::string& text, std::int64_t& stamp_ns) {
  std::size_t i = 0;
  const bool negative = !text.empty() && text[0] == '-';
  if (negative) ++i;
  std::int64_t seconds = 0, fraction_ns = 0;
  bool digits = false;
  for (; i < text.size() && std::isdigit(static_cast<unsigned char>(text[i])); ++i, digits = true) {
    if (seconds > 900'000'000LL) return false;  // keeps seconds * 1e9 within int64 (9e18)
    seconds = seconds * 10 + (text[i] - '0');
  }
  if (i < text.size() && text[i] == '.') {
    ++i;
    std::int64_t scale = 100'000'000;
    for (; i < text.size() && std::isdigit(static_cast<unsigned char>(text[i])); ++i, digits = true) {
      fraction_ns += (text[i] - '0') * scale;
      scale /= 10;
    }
  }
  if (i == text.size() && digits) {
    stamp_ns = (negative ? -1 : 1) * (seconds * 1'000'000'000LL + fraction_ns);
    return true;
  }
  char* end = nullptr;  // other spellings (1.7e9): through a double
  const double value = std::strtod(text.c_str(), &end);
  if (*end != '\0' || !std::isfinite(value) || std::abs(value) > 9e9) return false;
  stamp_ns = std::llround(value * 1e9);
  return true;
}

}  // namespace

Trajectory parse_tum(const std::string& text, const std::string& file, const ResourceLimits& limits) {
  Trajectory trajectory;
  std::istringstream in(text);
  std::size_t line_no = 0;
  for (std::string line; std::getline(in, line);) {
    ++line_no;
    std::istringstream words(line);
    std::vector<std::string> fields;
    for (std::string w; words >> w;) fields.push_back(w);
    if (fields.empty() || fields[0][0] == '#') continue;
    if (fields.size() != 8) {
      throw ParseError(file, line_no, "expected 8 values (timestamp tx ty tz qx qy qz qw), got " +
                                          std::to_string(fields.size()));
    }
    double v[8];
    for (int i = 0; i < 8; ++i) {
      char* end = nullptr;
      v[i] = std::strtod(fields[i].c_str(), &end);
      if (*end != '\0' || !std::isfinite(v[i])) {
        throw ParseError(file, line_no, "value " + std::to_string(i + 1) + " is not a finite number: '" + fields[i] + "'");
      }
    }
    Eigen::Quaterniond q(v[7], v[4], v[5], v[6]);
    if (std::abs(q.norm() - 1.0) > 1e-3) {
      throw ParseError(file, line_no, "quaternion is not of unit length (|q| = " + std::to_string(q.norm()) + ")");
    }
    if (trajectory.size() >= limits.max_elements) {
      throw ParseError(file, line_no, "more than the limit max_elements = " + std::to_string(limits.max_elements) + " poses");
    }
    PoseStamped pose;
    if (!parse_stamp_ns(fields[0], pose.stamp_ns)) {
      throw ParseError(file, line_no, "timestamp is not a number of seconds: '" + fields[0] + "'");
    }
    pose.T_frame_body = Eigen::Translation3d(v[1], v[2], v[3]) * q.normalized();
    trajectory.push_back(pose);
  }
  return trajectory;
}

Trajectory read_tum(const std::string& path, const ResourceLimits& limits) {
  return parse_tum(read_bounded_file(path, limits), path, limits);
}

std::string tum_line(const PoseStamped& pose) {
  const Eigen::Vector3d t = pose.T_frame_body.translation();
  const Eigen::Quaterniond q(pose.T_frame_body.rotation());
  // The stamp is printed from its integer nanoseconds so that it round-trips exactly.
  const long long s = pose.stamp_ns / 1000000000LL;
  const long long ns = pose.stamp_ns % 1000000000LL;
  char line[256];
  std::snprintf(line, sizeof(line), "%s%lld.%09lld %.9f %.9f %.9f %.9f %.9f %.9f %.9f", pose.stamp_ns < 0 ? "-" : "",
                std::llabs(s), std::llabs(ns), t.x(), t.y(), t.z(), q.x(), q.y(), q.z(), q.w());
  return line;
}

void write_tum(const std::string& path, const Trajectory& trajectory) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot open for writing");
  out << "# timestamp tx ty tz qx qy qz qw (s, m, unit quaternion; written by semmap)\n";
  for (const PoseStamped& pose : trajectory) out << tum_line(pose) << '\n';
  if (!out) throw std::runtime_error(path + ": write failed");
}

}  // namespace semmap
