#pragma once
// Numbers for people: "10", "0.5", "1e-06", never "10.000000".

#include <sstream>
#include <string>

namespace semmap {

inline std::string format_number(double value) {
  std::ostringstream out;
  out.precision(6);
  out << value;
  return out.str();
}

}  // namespace semmap
