#pragma once
// The words of a text line as the strict text readers (CARMEN, people tracks, CLiFF-map CSV) take
// them: blanks, trimming, and numbers read whole and locale-independently.

#include <charconv>
#include <cmath>
#include <cstdint>
#include <string_view>
#include <system_error>

namespace semmap::text {

inline bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

inline std::string_view trim(std::string_view s) {
  while (!s.empty() && is_blank(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_blank(s.back())) s.remove_suffix(1);
  return s;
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
