#pragma once
// One line per event on stderr: "2026-12-14T19:05:04.123Z INFO  robot1/player: message".
// Lines from threads and processes never interleave (each is a single write).

#include <string>

namespace semmap::runtime {

enum class LogLevel { kInfo, kWarn, kError };

class Logger {
 public:
  // robot and component may be empty (the launcher's own lines use "launcher").
  Logger(std::string robot, std::string component);

  void info(const std::string& message) const { log(LogLevel::kInfo, message); }
  void warn(const std::string& message) const { log(LogLevel::kWarn, message); }
  void error(const std::string& message) const { log(LogLevel::kError, message); }
  void log(LogLevel level, const std::string& message) const;

  const std::string& robot() const { return robot_; }
  const std::string& component() const { return component_; }

 private:
  std::string robot_;
  std::string component_;
  std::string prefix_;
};

// The whole line, as Logger writes it (for tests and for callers that collect lines).
std::string format_log_line(LogLevel level, const std::string& who, const std::string& message);

}  // namespace semmap::runtime
