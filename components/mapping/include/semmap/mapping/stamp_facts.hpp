#pragma once
// What a sequence of stamps looks like, counted once: real logs repeat stamps, print them with too
// few digits, or write 0 for all (csail, orebro). The scan sources' warning and eval-trajectory's
// choice of pose matching both read these facts and word them for their own user.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace semmap::mapping {

struct StampFacts {
  std::size_t count = 0;
  std::size_t distinct = 0;
  bool all_zero = false;
  std::size_t backwards = 0;  // stamps lower than the one before
  std::size_t first_backwards = 0;  // index of the first of them (valid when backwards > 0)
  bool increasing() const { return distinct == count && backwards == 0; }
};

inline StampFacts stamp_facts(const std::vector<std::int64_t>& stamps_ns) {
  StampFacts f;
  f.count = stamps_ns.size();
  f.all_zero = std::all_of(stamps_ns.begin(), stamps_ns.end(), [](std::int64_t s) { return s == 0; });
  std::vector<std::int64_t> sorted = stamps_ns;
  std::sort(sorted.begin(), sorted.end());
  f.distinct = static_cast<std::size_t>(std::unique(sorted.begin(), sorted.end()) - sorted.begin());
  for (std::size_t i = 1; i < stamps_ns.size(); ++i) {
    if (stamps_ns[i] >= stamps_ns[i - 1]) continue;
    if (f.backwards++ == 0) f.first_backwards = i;
  }
  return f;
}

}  // namespace semmap::mapping
