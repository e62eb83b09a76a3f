#include "semmap/recorder/text_log.hpp"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>

namespace semmap::recorder {

TextLog::TextLog(const std::string& path, const std::string& header_line) : path_(path) {
  std::error_code ec;
  std::filesystem::create_directories(std::filesystem::path(path).parent_path(), ec);
  if (ec) throw std::runtime_error(path + ": cannot create its directory: " + ec.message());
  out_.open(path);
  if (!out_) throw std::runtime_error(path + ": cannot open for writing");
  out_ << header_line << '\n' << std::flush;
}

void TextLog::append(const std::string& line) {
  out_ << line << '\n' << std::flush;
  if (!out_) throw std::runtime_error(path_ + ": write failed");
}

std::string tum_line(long long stamp_ns, double tx, double ty, double tz, double qx, double qy, double qz, double qw) {
  char line[256];
  std::snprintf(line, sizeof(line), "%s%lld.%09lld %.9f %.9f %.9f %.9f %.9f %.9f %.9f", stamp_ns < 0 ? "-" : "",
                std::llabs(stamp_ns / 1000000000LL), std::llabs(stamp_ns % 1000000000LL), tx, ty, tz, qx, qy, qz, qw);
  return line;
}

}  // namespace semmap::recorder
