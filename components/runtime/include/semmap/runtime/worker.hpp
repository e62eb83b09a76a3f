#pragma once
// A component's own thread: started with a body, asked to stop from stop(), and able to sleep
// without delaying a stop (sources pace their output with it).

#include <chrono>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <thread>

namespace semmap::runtime {

class Worker {
 public:
  using Clock = std::chrono::steady_clock;

  Worker() = default;
  ~Worker() { stop(); }
  Worker(const Worker&) = delete;
  Worker& operator=(const Worker&) = delete;

  void start(std::function<void()> body) { thread_ = std::thread(std::move(body)); }

  // Asks the body to end and waits for it. Idempotent.
  void stop() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stopping_ = true;
    }
    wake_.notify_all();
    if (thread_.joinable()) thread_.join();
  }

  // Sleeps until `deadline`; returns false (at once) when a stop was asked.
  bool sleep_until(Clock::time_point deadline) {
    std::unique_lock<std::mutex> lock(mutex_);
    return !wake_.wait_until(lock, deadline, [this] { return stopping_; });
  }

  enum class Wait { kReady, kStopped, kTimedOut };

  // Polls `ready` every 20 ms until it holds, a stop is asked, or `timeout` passes.
  Wait wait_until_ready(const std::function<bool()>& ready, std::chrono::duration<double> timeout) {
    const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(timeout);
    while (!ready()) {
      if (Clock::now() > deadline) return Wait::kTimedOut;
      if (!sleep_until(Clock::now() + std::chrono::milliseconds(20))) return Wait::kStopped;
    }
    return Wait::kReady;
  }

 private:
  std::thread thread_;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stopping_ = false;
};

}  // namespace semmap::runtime
