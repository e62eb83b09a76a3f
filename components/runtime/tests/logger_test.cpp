#include "semmap/runtime/logger.hpp"

#include <regex>

#include <gtest/gtest.h>

namespace semmap::runtime {
namespace {

TEST(Logger, OneLineWithTimeLevelAndWho) {
  const std::string line = format_log_line(LogLevel::kWarn, "robot1/player", "skipped bad.pcd\nsecond line");
  EXPECT_TRUE(std::regex_match(line, std::regex(R"(\d{4}-\d\d-\d\dT\d\d:\d\d:\d\d\.\d{3}Z WARN  robot1/player: skipped bad\.pcd second line\n)")))
      << line;
}

}  // namespace
}  // namespace semmap::runtime
