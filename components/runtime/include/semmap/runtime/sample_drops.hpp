#pragma once
// The samples a component's readers refused: counted for its status, and logged once per cause
// (a writer flooding one defect must not flood the log, and a new defect is still seen).

#include <atomic>
#include <cstdint>
#include <mutex>
#include <set>
#include <string>

#include "semmap/runtime/logger.hpp"

namespace semmap::runtime {

class SampleDrops {
 public:
  explicit SampleDrops(Logger logger) : logger_(std::move(logger)) {}

  // One refused sample of `topic`: `cause` is the fixed phrase (the key for logging once),
  // `text` the whole description with its value.
  void record(const std::string& topic, const std::string& cause, const std::string& text);

  std::uint64_t count() const { return count_; }
  // "" when nothing was dropped, else "dropped N bad sample(s), last: <topic>: <text>".
  std::string summary() const;

 private:
  // Beyond this many distinct causes, new ones are counted without a line (a bounded set).
  static constexpr std::size_t kMaxLoggedCauses = 64;

  Logger logger_;
  std::atomic<std::uint64_t> count_{0};
  mutable std::mutex mutex_;
  std::set<std::string> logged_;  // topic + cause
  std::string last_;
};

}  // namespace semmap::runtime
