#include "semmap/core/robot_id.hpp"

#include <cstdio>

namespace semmap {

bool is_valid_robot_id(std::string_view id) {
  if (id.empty() || id.size() > kMaxRobotIdLength) return false;
  for (char c : id) {
    const bool ok = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
    if (!ok) return false;
  }
  return true;
}

std::optional<std::string> robot_id_problem(std::string_view id) {
  if (is_valid_robot_id(id)) return std::nullopt;
  if (id.empty()) return std::string("the robot id is empty (1 to 64 of A-Z a-z 0-9 _ -)");
  return "robot id '" + printable(id) + "' is not 1 to 64 of A-Z a-z 0-9 _ - (" + std::to_string(id.size()) +
         " bytes)";
}

std::string printable(std::string_view text, std::size_t max_chars) {
  std::string out;
  for (std::size_t i = 0; i < text.size() && i < max_chars; ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c >= 0x20 && c < 0x7f && c != '\\') {
      out += static_cast<char>(c);
    } else {
      char escaped[8];
      std::snprintf(escaped, sizeof escaped, "\\x%02x", c);
      out += escaped;
    }
  }
  if (text.size() > max_chars) out += "...";
  return out;
}

}  // namespace semmap
