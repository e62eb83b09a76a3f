#pragma once
// Helpers of the in-process DDS tests: a domain of the test process's own, and polling.

#include <unistd.h>

#include <chrono>
#include <thread>

#include "semmap/runtime/dds_settings.hpp"

namespace semmap::runtime::testing {

inline DdsSettings isolated_settings() {
  DdsSettings settings;
  // Tests run side by side: a domain of their own unless the environment chose one.
  settings.domain_id = 150 + static_cast<int>(getpid() % 80);
  return settings;
}

template <class Predicate>
bool wait_until(Predicate predicate, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!predicate()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

}  // namespace semmap::runtime::testing
