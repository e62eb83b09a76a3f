#pragma once
// Runs one component: start, a status heartbeat on semmap/status, failure detection, stop.
// Exceptions from the component are caught here and reported with its robot and name.

#include <atomic>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include <semmap/msg/StatusPubSubTypes.h>

#include "semmap/runtime/component.hpp"
#include "semmap/runtime/writer.hpp"

namespace semmap::runtime {

enum class HostState { kCreated, kRunning, kDone, kFailed, kStopped };

class ComponentHost {
 public:
  // The component must already be configured.
  ComponentHost(std::unique_ptr<Component> component, std::string type, ComponentContext context);
  ~ComponentHost();

  // Starts the component; on an exception the host is kFailed and the reason is logged.
  void start();
  // Stops the component (flushing its outputs) and the heartbeat. Idempotent.
  void stop();
  // Polls the component: moves to kDone or kFailed (stopping a failed component).
  HostState poll();

  HostState state() const { return state_; }
  const std::string& failure_message() const { return failure_message_; }
  const ComponentContext& context() const { return context_; }
  // The component's own progress note ("published 40 scans, ...").
  std::string progress() const { return component_->progress(); }
  // True once the component reported done (it stays true after the stop).
  bool finished() const { return finished_; }

 private:
  void publish_status();
  // The component's progress and, when its readers refused samples, how many and the last cause.
  std::string status_note() const;
  void heartbeat_loop();
  void fail(const std::string& why);

  std::unique_ptr<Component> component_;
  std::string type_;
  ComponentContext context_;
  std::unique_ptr<Writer<msg::StatusPubSubType>> status_writer_;
  std::atomic<HostState> state_{HostState::kCreated};
  std::string failure_message_;
  std::mutex mutex_;       // guards stopping_
  std::mutex poll_mutex_;  // serialises state changes between the heartbeat and the launcher
  std::condition_variable wake_;
  bool stopping_ = false;
  std::atomic<bool> finished_{false};
  std::thread heartbeat_;
};

}  // namespace semmap::runtime
