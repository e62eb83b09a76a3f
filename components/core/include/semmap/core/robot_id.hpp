#pragma once
// A robot id names folders, log lines and DDS instances, so it is one safe word everywhere
// (configs, samples, file names): 1 to 64 of [A-Za-z0-9_-]. No '/', '.', blank or control
// character can make it a path or forge a log line.

#include <optional>
#include <string>
#include <string_view>

namespace semmap {

inline constexpr std::size_t kMaxRobotIdLength = 64;

bool is_valid_robot_id(std::string_view id);

// nullopt when valid, else why not, with the id shown safely (control characters escaped, cut to 80).
std::optional<std::string> robot_id_problem(std::string_view id);

// Text safe to print in a log line: control characters and non-ASCII bytes as \xNN, at most
// max_chars characters of the original (then "...").
std::string printable(std::string_view text, std::size_t max_chars = 80);

}  // namespace semmap
