#pragma once
// The interface every component implements, and what the runtime hands it.
//
// Life cycle: configure(params) reads and validates parameters (no DDS, no side effects, so the
// launcher's --check can run it for every component), start(context) creates DDS entities and
// starts work, stop() ends work and flushes outputs. A source reports done() when it has no more
// work; the launcher may then end the run.

#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "semmap/core/config.hpp"
#include "semmap/core/resource_limits.hpp"
#include "semmap/runtime/logger.hpp"
#include "semmap/runtime/participant.hpp"
#include "semmap/runtime/sample_drops.hpp"

namespace semmap::runtime {

struct ComponentContext {
  ComponentContext(std::string robot_id_, std::string name_, std::shared_ptr<Participant> participant_, Logger logger_)
      : robot_id(std::move(robot_id_)),
        name(std::move(name_)),
        participant(std::move(participant_)),
        logger(std::move(logger_)),
        limits(default_resource_limits()) {}

  std::string robot_id;                      // the robot this instance serves
  std::string name;                          // the component's name within the robot
  std::shared_ptr<Participant> participant;  // shared by the components of one process
  Logger logger;
  ResourceLimits limits;                     // what one sample may claim (the process's: the config's limits:)
  std::shared_ptr<SampleDrops> drops;        // the readers' refused samples (the host creates it)
};

// Counters a component keeps for its status heartbeat.
struct ComponentCounters {
  std::atomic<std::uint64_t> samples_in{0};
  std::atomic<std::uint64_t> samples_out{0};
};

class Component {
 public:
  virtual ~Component() = default;
  // Throws config::ConfigError naming the key for unknown keys or bad values.
  virtual void configure(const config::Node& params) = 0;
  virtual void start(ComponentContext& context) = 0;
  virtual void stop() = 0;
  virtual bool done() const { return false; }
  // A short note for the status heartbeat (e.g. "played 12 of 20 scans").
  virtual std::string progress() const { return {}; }
  const ComponentCounters& counters() const { return counters_; }

  // Set when the component's own threads or callbacks hit an error they cannot recover from; the
  // host then stops the component and reports it (an own process exits non-zero and is restarted).
  std::optional<std::string> failure() const {
    std::lock_guard<std::mutex> lock(failure_mutex_);
    return failure_;
  }

 protected:
  void report_failure(const std::string& why) {
    std::lock_guard<std::mutex> lock(failure_mutex_);
    if (!failure_) failure_ = why;
  }

  ComponentCounters counters_;

 private:
  mutable std::mutex failure_mutex_;
  std::optional<std::string> failure_;
};

}  // namespace semmap::runtime
