#pragma once
// The shape every options struct's Validate() returns: which field broke which rule.

#include <optional>
#include <sstream>
#include <string>

namespace semmap {

struct OptionError {
  std::string field;  // the field name, as the config key spells it
  std::string rule;   // what the value must satisfy, with the value found
};

// Helpers for Validate() implementations: return the first failed rule.
template <class T>
std::optional<OptionError> require_positive(const std::string& field, T value) {
  if (value > T{0}) return std::nullopt;
  std::ostringstream rule;
  rule << "must be > 0 (got " << value << ")";
  return OptionError{field, rule.str()};
}

template <class T>
std::optional<OptionError> require_non_negative(const std::string& field, T value) {
  if (value >= T{0}) return std::nullopt;
  std::ostringstream rule;
  rule << "must be >= 0 (got " << value << ")";
  return OptionError{field, rule.str()};
}

template <class T>
std::optional<OptionError> require_in_range(const std::string& field, T value, T low, T high) {
  if (value >= low && value <= high) return std::nullopt;
  std::ostringstream rule;
  rule << "must be in [" << low << ", " << high << "] (got " << value << ")";
  return OptionError{field, rule.str()};
}

}  // namespace semmap
