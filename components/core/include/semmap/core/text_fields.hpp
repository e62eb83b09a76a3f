#pragma once
// The words of a text line as the strict text readers (CARMEN, people tracks, CLiFF-map CSV) take
// them: blanks, trimming, and numbers read whole and locale-independently.

#include <charconv>
#include <cmath>
#include <cstdint>
#include <string_view>
#include <system_error>
#include <vector>

namespace semmap::text {

inline bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

inline std::string_view trim(std::string_view s) {
  while (!s.empty() && is_blank(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_blank(s.back())) s.remove_suffix(1);
  return s;
}

// Calls on_line(line, line_number) for every line of text that is not blank, trimmed; lines are
// numbered from 1 as an editor shows them.
template <typename OnLine>
void for_each_line(std::string_view text, OnLine on_line) {
  std::size_t line_no = 0;
  for (std::size_t begin = 0; begin < text.size();) {
    std::size_t end = text.find('\n', begin);
    if (end == std::string_view::npos) end = text.size();
    ++line_no;
    const std::string_view line = trim(text.substr(begin, end - begin));
    begin = end + 1;
    if (!line.empty()) on_line(line, line_no);
  }
}

// The comma-separated fields of a line, each trimmed (an empty line is one empty field).
inline std::vector<std::string_view> split_commas(std::string_view line) {
  std::vector<std::string_view> fields;
  for (std::size_t begin = 0;;) {
    const std::size_t comma = line.find(',', begin);
    fields.push_back(trim(line.substr(begin, comma == std::string_view::npos ? std::string_view::npos : comma - begin)));
    if (comma == std::string_view::npos) return fields;
    begin = comma + 1;
  }
}

// std::from_chars: locale-independent, and it takes the whole word or nothing (no "0x10", no
// "1e", no "1,2"); NaN and infinities are not finite and are refused.
inline bool parse_finite(std::string_view word, double& value) {
  const char* end = word.data() + word.size();
  const auto [ptr, ec] = std::from_chars(word.data(), end, value);
  return ec == std::errc() && ptr == end && std::isfinite(value);
}

// A whole word of decimal digits (no sign, no blanks, no trailing characters) that fits in 64 bits.
inline bool parse_unsigned(std::string_view word, std::uint64_t& value) {
  if (word.empty() || word.front() < '0' || word.front() > '9') return false;
  const char* end = word.data() + word.size();
  const auto [ptr, ec] = std::from_chars(word.data(), end, value);
  return ec == std::errc() && ptr == end;
}

}  // namespace semmap::text
