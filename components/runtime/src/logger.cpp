#include "semmap/runtime/logger.hpp"

#include <unistd.h>

#include <chrono>
#include <ctime>

namespace semmap::runtime {

Logger::Logger(std::string robot, std::string component)
    : robot_(std::move(robot)), component_(std::move(component)) {
  prefix_ = robot_.empty() ? component_ : robot_ + "/" + component_;
}

std::string format_log_line(LogLevel level, const std::string& who, const std::string& message) {
  const auto now = std::chrono::system_clock::now();
  const std::time_t seconds = std::chrono::system_clock::to_time_t(now);
  const auto millis =
      std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count() % 1000;
  std::tm utc{};
  gmtime_r(&seconds, &utc);
  char stamp[40];
  std::strftime(stamp, sizeof(stamp), "%Y-%m-%dT%H:%M:%S", &utc);
  const char* level_name = level == LogLevel::kInfo ? "INFO " : level == LogLevel::kWarn ? "WARN " : "ERROR";
  char millis_text[8];
  std::snprintf(millis_text, sizeof(millis_text), ".%03dZ", static_cast<int>(millis));
  std::string line = std::string(stamp) + millis_text + " " + level_name + " " + who + ": ";
  // One event, one line: embedded newlines would break log parsing.
  for (char c : message) line += (c == '\n' || c == '\r') ? ' ' : c;
  line += '\n';
  return line;
}

void Logger::log(LogLevel level, const std::string& message) const {
  const std::string line = format_log_line(level, prefix_, message);
  // A single write keeps lines whole across threads and processes sharing stderr.
  ssize_t ignored = ::write(STDERR_FILENO, line.data(), line.size());
  (void)ignored;
}

}  // namespace semmap::runtime
