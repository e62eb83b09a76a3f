#include "semmap/runtime/component_host.hpp"

#include <chrono>

#include "semmap/runtime/topics.hpp"

namespace semmap::runtime {
namespace {

msg::ComponentState to_msg_state(HostState state) {
  switch (state) {
    case HostState::kCreated: return msg::ComponentState::STARTING;
    case HostState::kRunning: return msg::ComponentState::RUNNING;
    case HostState::kDone: return msg::ComponentState::DONE;
    case HostState::kFailed: return msg::ComponentState::FAILED;
    case HostState::kStopped: return msg::ComponentState::STOPPED;
  }
  return msg::ComponentState::FAILED;
}

std::int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

}  // namespace

ComponentHost::ComponentHost(std::unique_ptr<Component> component, std::string type, ComponentContext context)
    : component_(std::move(component)), type_(std::move(type)), context_(std::move(context)) {
  if (!context_.drops) context_.drops = std::make_shared<SampleDrops>(context_.logger);
}

ComponentHost::~ComponentHost() { stop(); }

void ComponentHost::start() {
  try {
    status_writer_ = std::make_unique<Writer<msg::StatusPubSubType>>(context_.participant, topics::kStatus);
    component_->start(context_);
    state_ = HostState::kRunning;
    context_.logger.info("started (" + type_ + ")");
  } catch (const std::exception& e) {
    fail(std::string("failed to start: ") + e.what());
  }
  publish_status();
  heartbeat_ = std::thread([this] { heartbeat_loop(); });
}

void ComponentHost::fail(const std::string& why) {
  failure_message_ = why;
  state_ = HostState::kFailed;
  context_.logger.error(why);
  try {
    component_->stop();
  } catch (const std::exception& e) {
    context_.logger.error(std::string("stop after failure threw: ") + e.what());
  }
}

HostState ComponentHost::poll() {
  std::lock_guard<std::mutex> guard(poll_mutex_);
  if (state_ != HostState::kRunning) return state_;
  if (auto failure = component_->failure()) {
    fail("failed: " + *failure);
    publish_status();
  } else if (component_->done()) {
    state_ = HostState::kDone;
    finished_ = true;
    context_.logger.info("done" + (component_->progress().empty() ? "" : " (" + component_->progress() + ")"));
    publish_status();
  }
  return state_;
}

void ComponentHost::stop() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (stopping_) return;
    stopping_ = true;
  }
  wake_.notify_all();
  if (heartbeat_.joinable()) heartbeat_.join();
  std::lock_guard<std::mutex> guard(poll_mutex_);
  const HostState state = state_;
  if (state == HostState::kRunning || state == HostState::kDone) {
    try {
      component_->stop();
      if (auto failure = component_->failure()) {
        // Its end-of-run work failed (e.g. out_dir files that could not be written): a failure,
        // not a clean stop.
        failure_message_ = "failed while stopping: " + *failure;
        state_ = HostState::kFailed;
        context_.logger.error(failure_message_);
      } else {
        state_ = HostState::kStopped;
        const std::string note = status_note();
        context_.logger.info("stopped" + (note.empty() ? "" : " (" + note + ")"));
      }
    } catch (const std::exception& e) {
      failure_message_ = std::string("failed to stop: ") + e.what();
      state_ = HostState::kFailed;
      context_.logger.error(failure_message_);
    }
  }
  if (status_writer_) {
    publish_status();
    status_writer_.reset();
  }
}

std::string ComponentHost::status_note() const {
  std::string note = component_->progress();
  const std::string dropped = context_.drops->summary();
  if (!dropped.empty()) note += (note.empty() ? "" : "; ") + dropped;
  return note;
}

void ComponentHost::publish_status() {
  if (!status_writer_) return;
  msg::Status status;
  status.robot_id(context_.robot_id);
  status.header().stamp_ns(now_ns());
  status.component_name(context_.name);
  status.type(type_);
  status.state(to_msg_state(state_));
  status.message(state_ == HostState::kFailed ? failure_message_ : status_note());
  status.samples_in(component_->counters().samples_in);
  status.samples_out(component_->counters().samples_out);
  status_writer_->write(status);
}

void ComponentHost::heartbeat_loop() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (!stopping_) {
    wake_.wait_for(lock, std::chrono::seconds(1), [this] { return stopping_; });
    if (stopping_) break;
    lock.unlock();
    poll();
    publish_status();
    lock.lock();
  }
}

}  // namespace semmap::runtime
