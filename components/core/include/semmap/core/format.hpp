#pragma once
// Numbers for people: "10", "0.5", "1e-06", never "10.000000".

#include <cstddef>
#include <sstream>
#include <string>

namespace semmap {

inline std::string format_number(double value) {
  std::ostringstream out;
  out.precision(6);
  out << value;
  return out.str();
}

// A byte count in the largest binary unit that keeps it >= 1: "512 B", "1.5 KiB", "7.63 GiB".
inline std::string format_bytes(std::size_t bytes) {
  const char* units[] = {"B", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
  double value = static_cast<double>(bytes);
  int unit = 0;
  while (value >= 1024.0 && unit < 6) {
    value /= 1024.0;
    ++unit;
  }
  std::ostringstream out;
  out.precision(3);
  out << value << ' ' << units[unit];
  return out.str();
}

}  // namespace semmap
