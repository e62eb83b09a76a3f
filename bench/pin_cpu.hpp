#pragma once
// Benchmarks compare one thread with one thread: the process is pinned to the CPU it runs on, so
// the scheduler cannot move it mid-measurement.

#include <sched.h>

#include <algorithm>
#include <optional>

namespace semmap::bench {

// The CPU pinned to, or nullopt when sched_setaffinity failed (then the run is unpinned).
inline std::optional<int> pin_to_current_cpu() {
  const int cpu = std::max(0, sched_getcpu());
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(cpu, &set);
  if (sched_setaffinity(0, sizeof(set), &set) != 0) return std::nullopt;
  return cpu;
}

}  // namespace semmap::bench
