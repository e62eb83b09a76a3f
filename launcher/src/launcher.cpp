#include "launcher.hpp"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <memory>
#include <optional>
#include <mutex>
#include <set>
#include <thread>

#include "child_process.hpp"
#include "semmap/core/format.hpp"
#include "semmap/runtime/component_host.hpp"
#include "semmap/runtime/robot_claims.hpp"

namespace semmap::launcher {
namespace {

using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

// How long a starting launcher listens for other launchers' claims before it starts anything
// (discovery on this machine takes tens of ms; a claim that comes later still stops the run).
constexpr auto kClaimWait = 300ms;

// The signals the launcher waits for (blocked, taken with sigtimedwait).
sigset_t launcher_signals() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGHUP);  // a closed terminal or ssh session: end the run cleanly, like SIGTERM
  sigaddset(&set, SIGCHLD);
  return set;
}

bool is_stop_signal(int signo) { return signo == SIGINT || signo == SIGTERM || signo == SIGHUP; }

// Waits up to `timeout` for SIGINT, SIGTERM, SIGHUP or SIGCHLD; returns the signal, or 0.
int wait_signal(std::chrono::milliseconds timeout) {
  const sigset_t set = launcher_signals();
  timespec ts{static_cast<time_t>(timeout.count() / 1000), static_cast<long>((timeout.count() % 1000) * 1000000)};
  const int signo = sigtimedwait(&set, nullptr, &ts);
  return signo > 0 ? signo : 0;
}

std::string signal_name(int signo) {
  return signo == SIGINT ? "SIGINT" : signo == SIGTERM ? "SIGTERM" : signo == SIGHUP ? "SIGHUP" : "a signal";
}

struct Supervised {
  std::unique_ptr<ChildProcess> process;
  int restarts = 0;
  double next_backoff_s = 0;
  std::optional<Clock::time_point> restart_at;
  bool failed_for_good = false;
};

std::string host_state_name(runtime::HostState state) {
  switch (state) {
    case runtime::HostState::kCreated: return "created";
    case runtime::HostState::kRunning: return "running";
    case runtime::HostState::kDone: return "done";
    case runtime::HostState::kFailed: return "FAILED";
    case runtime::HostState::kStopped: return "stopped";
  }
  return "?";
}

}  // namespace

void block_launcher_signals() {
  const sigset_t set = launcher_signals();
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
  // A closed stdout or stderr (`semmap-launch cfg 2>&1 | head -2`) must not kill the run: writes
  // then fail with EPIPE and are dropped, and the run still stops cleanly and writes its outputs.
  ::signal(SIGPIPE, SIG_IGN);
}

int run_launch(LaunchConfig& config) {
  const runtime::Logger log("", "launcher");
  const int domain = runtime::effective_domain_id(config.dds);
  log.info("config " + config.path + ": " + std::to_string(config.components.size()) + " component(s), DDS domain " +
           std::to_string(domain) + ", profile " + config.dds.participant_profile +
           (config.dds.security.enabled() ? ", DDS Security as " + config.dds.security.identity_certificate : ""));

  // Inline components share one participant; own-process ones get theirs in the child.
  std::shared_ptr<runtime::Participant> participant;
  std::vector<std::unique_ptr<runtime::ComponentHost>> hosts;
  std::map<std::string, Supervised> children;
  bool any_failed = false;

  // Own-process components run this binary again: name it, before anything starts, when it cannot run.
  if (std::any_of(config.components.begin(), config.components.end(), [](const ComponentSpec& s) { return s.own_process; })) {
    std::string note;
    launcher_executable(note);  // throws naming the binary; main ends the run with 1
    if (!note.empty()) log.warn(note);
  }

  // One launcher per component of a robot on the domain (docs/security.md): announce ours, give the
  // others' announcements a moment to arrive, and refuse to start what another launcher already runs.
  participant = std::make_shared<runtime::Participant>(config.dds, "semmap-launch");
  const runtime::Claimant self = runtime::Claimant::self(config.path);
  ::setenv("SEMMAP_RUN_ID", self.id().c_str(), 1);  // children inherit it: a restarted recorder resumes
  std::mutex refused_mutex;
  std::optional<std::string> refused;
  std::vector<runtime::ClaimedComponent> claimed;
  for (const ComponentSpec& spec : config.components) claimed.push_back({spec.robot_id, spec.name});
  auto claims = std::make_unique<runtime::RobotClaims>(participant, claimed, self, [&](const runtime::ClaimConflict& c) {
    const std::string what = c.component.full_name() + " is also run by " + c.other.describe();
    if (!c.we_started_later) {
      log.warn(what + ", which started later and refuses to run it");
      return;
    }
    std::lock_guard<std::mutex> lock(refused_mutex);
    if (!refused) refused = what;
  });
  auto refusal = [&]() -> std::optional<std::string> {
    std::lock_guard<std::mutex> lock(refused_mutex);
    if (!refused) return std::nullopt;
    return *refused + ", started earlier: two launchers would interleave its samples under one robot id "
                      "(stop the other launcher, or give this robot another id)";
  };
  std::this_thread::sleep_for(kClaimWait);
  if (const auto why = refusal()) {
    log.error("refusing to run: " + *why);
    return 1;
  }

  for (ComponentSpec& spec : config.components) {
    if (spec.own_process) {
      Supervised s;
      s.process = std::make_unique<ChildProcess>(spec.full_name(), config.path);
      s.next_backoff_s = config.restart.backoff_initial_s;
      children.emplace(spec.full_name(), std::move(s));
      continue;
    }
    runtime::ComponentContext context{spec.robot_id, spec.name, participant, runtime::Logger(spec.robot_id, spec.name)};
    hosts.push_back(std::make_unique<runtime::ComponentHost>(std::move(spec.configured), spec.type, std::move(context)));
  }
  for (auto& [name, child] : children) {
    try {
      child.process->spawn();
      runtime::Logger(name.substr(0, name.find('/')), name.substr(name.find('/') + 1))
          .info("process started (pid " + std::to_string(child.process->pid()) + ")");
    } catch (const std::exception& e) {
      log.error(name + ": " + e.what());
      child.failed_for_good = true;
      any_failed = true;
    }
  }
  for (auto& host : hosts) host->start();

  const std::set<std::string> wait_for(config.run_until_done.begin(), config.run_until_done.end());
  std::optional<Clock::time_point> stop_at;
  std::string stop_reason;
  while (true) {
    const int signo = wait_signal(50ms);
    if (is_stop_signal(signo)) {
      stop_reason = "received " + signal_name(signo);
      break;
    }
    if (const auto why = refusal()) {  // a claim that arrived after the start (discovery under load)
      log.error("refusing to run: " + *why);
      stop_reason = "another launcher runs the same component";
      any_failed = true;
      break;
    }
    // Reap every child that ended, and schedule its restart.
    pid_t pid;
    int status;
    while ((pid = ::waitpid(-1, &status, WNOHANG)) > 0) {
      for (auto& [name, child] : children) {
        if (child.process->pid() != pid) continue;
        const bool was_done = child.process->reported_done();
        const std::string how = child.process->on_exit(status);
        const runtime::Logger who(name.substr(0, name.find('/')), name.substr(name.find('/') + 1));
        if (child.process->exited_cleanly() && was_done) {
          who.info("process " + how + " after finishing");
          continue;
        }
        if (Clock::now() - child.process->started_at() > std::chrono::duration<double>(config.restart.reset_after_s)) {
          child.next_backoff_s = config.restart.backoff_initial_s;
        }
        if (!child.process->exec_failure().empty()) {
          who.error("process " + how + ": " + child.process->exec_failure() + "; failed for good (restarting cannot help)");
          child.failed_for_good = true;
          any_failed = true;
          continue;
        }
        if (child.restarts >= config.restart.max_restarts) {
          who.error("process " + how + "; restarted " + std::to_string(child.restarts) + " time(s) already: failed for good");
          child.failed_for_good = true;
          any_failed = true;
          continue;
        }
        who.warn("process " + how + "; restarting in " + format_number(child.next_backoff_s) + " s (restart " +
                 std::to_string(child.restarts + 1) + " of at most " + std::to_string(config.restart.max_restarts) + ")");
        child.restart_at = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                              std::chrono::duration<double>(child.next_backoff_s));
        child.next_backoff_s = std::min(child.next_backoff_s * 2, config.restart.backoff_max_s);
      }
    }
    for (auto& [name, child] : children) {
      if (child.restart_at && Clock::now() >= *child.restart_at) {
        child.restart_at.reset();
        ++child.restarts;
        try {
          child.process->spawn();
          runtime::Logger(name.substr(0, name.find('/')), name.substr(name.find('/') + 1))
              .info("process restarted (pid " + std::to_string(child.process->pid()) + ", restart " +
                    std::to_string(child.restarts) + ")");
        } catch (const std::exception& e) {
          log.error(name + ": " + e.what());
          child.failed_for_good = true;
          any_failed = true;
        }
      }
      child.process->poll_done();
    }

    // Completion: every component in run_until_done has finished (or can no longer finish).
    std::size_t finished = 0, unfinishable = 0, alive = 0;
    for (auto& host : hosts) {
      const runtime::HostState state = host->poll();
      const std::string full = host->context().robot_id + "/" + host->context().name;
      if (state == runtime::HostState::kFailed) any_failed = true;
      if (state == runtime::HostState::kRunning || state == runtime::HostState::kDone) ++alive;
      if (!wait_for.count(full)) continue;
      if (state == runtime::HostState::kDone) ++finished;
      if (state == runtime::HostState::kFailed) ++unfinishable;
    }
    for (auto& [name, child] : children) {
      if (!child.failed_for_good) ++alive;
      if (!wait_for.count(name)) continue;
      if (child.process->reported_done()) ++finished;
      if (child.failed_for_good) ++unfinishable;
    }
    if (alive == 0) {
      stop_reason = "no component is running";
      break;
    }
    if (!wait_for.empty() && unfinishable > 0) {
      stop_reason = "a component the run waits for has failed";
      break;
    }
    if (!wait_for.empty() && finished == wait_for.size()) {
      if (!stop_at) {
        stop_at = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(config.linger_s));
        log.info("every component in run_until_done has finished; stopping in " + format_number(config.linger_s) + " s");
      } else if (Clock::now() >= *stop_at) {
        stop_reason = "run complete";
        break;
      }
    }
  }

  log.info("stopping: " + stop_reason);
  for (auto& host : hosts) host->stop();
  for (auto& [name, child] : children) child.process->signal(SIGTERM);
  const auto deadline = Clock::now() + 5s;
  auto any_running = [&] {
    return std::any_of(children.begin(), children.end(), [](const auto& c) { return c.second.process->running(); });
  };
  while (any_running() && Clock::now() < deadline) {
    pid_t pid;
    int status;
    while ((pid = ::waitpid(-1, &status, WNOHANG)) > 0) {
      for (auto& [name, child] : children) {
        if (child.process->pid() == pid) {
          const std::string how = child.process->on_exit(status);
          if (!child.process->exited_cleanly()) {
            log.warn(name + ": process " + how + " while stopping");
          }
        }
      }
    }
    if (any_running()) wait_signal(20ms);
  }
  for (auto& [name, child] : children) {
    if (child.process->running()) {
      log.warn(name + ": did not stop within 5 s; killing it");
      child.process->signal(SIGKILL);
      int status;
      ::waitpid(child.process->pid(), &status, 0);
      child.process->on_exit(status);
    }
  }

  for (auto& host : hosts) {
    if (host->state() == runtime::HostState::kFailed) any_failed = true;
    const std::string state = host->finished() && host->state() == runtime::HostState::kStopped
                                  ? "done"
                                  : host_state_name(host->state());
    const std::string detail = host->failure_message().empty() ? host->progress() : host->failure_message();
    log.info("summary: " + host->context().robot_id + "/" + host->context().name + " " + state +
             (detail.empty() ? "" : ": " + detail));
  }
  for (auto& [name, child] : children) {
    log.info("summary: " + name + (child.failed_for_good ? " FAILED for good" : child.process->reported_done() ? " done" : " stopped") +
             ", " + std::to_string(child.restarts) + " restart(s)");
  }
  hosts.clear();
  claims.reset();
  participant.reset();
  log.info(any_failed ? "finished with failures" : "finished");
  return any_failed ? 1 : 0;
}

int run_single_component(LaunchConfig& config, const std::string& full_name, int control_fd) {
  auto it = std::find_if(config.components.begin(), config.components.end(),
                         [&](const ComponentSpec& s) { return s.full_name() == full_name; });
  if (it == config.components.end()) {
    runtime::Logger("", "launcher").error("no component " + full_name + " in " + config.path);
    return 2;
  }
  ComponentSpec& spec = *it;
  auto participant = std::make_shared<runtime::Participant>(config.dds, full_name);
  runtime::ComponentContext context{spec.robot_id, spec.name, participant, runtime::Logger(spec.robot_id, spec.name)};
  runtime::ComponentHost host(std::move(spec.configured), spec.type, std::move(context));
  host.start();
  bool reported = false;
  int exit_code = 0;
  while (true) {
    const int signo = wait_signal(50ms);
    if (is_stop_signal(signo)) break;
    const runtime::HostState state = host.poll();
    if (state == runtime::HostState::kFailed) {
      exit_code = 1;
      break;
    }
    if (state == runtime::HostState::kDone && !reported) {
      reported = true;
      // Stay alive after finishing: TRANSIENT_LOCAL samples live as long as their writer.
      if (control_fd >= 0) {
        ssize_t ignored = ::write(control_fd, "DONE\n", 5);
        (void)ignored;
      }
    }
  }
  host.stop();
  if (host.state() == runtime::HostState::kFailed) exit_code = 1;
  return exit_code;
}

}  // namespace semmap::launcher
