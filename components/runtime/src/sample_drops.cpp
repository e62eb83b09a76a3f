#include "semmap/runtime/sample_drops.hpp"

namespace semmap::runtime {

void SampleDrops::record(const std::string& topic, const std::string& cause, const std::string& text) {
  ++count_;
  std::lock_guard<std::mutex> lock(mutex_);
  last_ = topic + ": " + text;
  if (logged_.size() >= kMaxLoggedCauses) return;
  if (!logged_.insert(topic + '\n' + cause).second) return;
  logger_.warn("dropped a sample of " + topic + ": " + text + " (further samples with this defect are counted in the status, not logged)");
}

std::string SampleDrops::summary() const {
  const std::uint64_t n = count_;
  if (n == 0) return {};
  std::lock_guard<std::mutex> lock(mutex_);
  return "dropped " + std::to_string(n) + " bad sample(s), last: " + last_;
}

}  // namespace semmap::runtime
