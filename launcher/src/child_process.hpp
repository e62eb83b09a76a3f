#pragma once
// One component in a process of its own: `semmap-launch --run-component ROBOT/NAME --control-fd 3
// CONFIG`. The child reports "DONE" on the control pipe; the parent restarts it when it dies.

#include <sys/types.h>

#include <chrono>
#include <string>

namespace semmap::launcher {

class ChildProcess {
 public:
  ChildProcess(std::string full_name, std::string config_path);
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  // Forks and execs the running launcher's own image (/proc/self/exe, so a binary deleted or
  // replaced since the launcher started still runs the same build); throws std::runtime_error
  // when that fails. An exec that fails in the child is reported by exec_failure().
  void spawn();
  // Set when the last child could not exec (why, naming the binary): restarting will not help.
  const std::string& exec_failure() const { return exec_failure_; }
  // Reads the control pipe without blocking; true once the child has reported DONE.
  bool poll_done();
  // Sends a signal (when running).
  void signal(int signo) const;
  // Records an exit that waitpid reported; returns a description ("exited with code 1", "killed by SIGKILL").
  std::string on_exit(int wait_status);

  pid_t pid() const { return pid_; }
  bool running() const { return pid_ > 0; }
  bool reported_done() const { return done_; }
  bool exited_cleanly() const { return clean_exit_; }
  const std::string& full_name() const { return full_name_; }
  std::chrono::steady_clock::time_point started_at() const { return started_at_; }

 private:
  std::string full_name_;
  std::string config_path_;
  pid_t pid_ = -1;
  int control_fd_ = -1;
  bool done_ = false;
  bool clean_exit_ = false;
  std::string control_buffer_;
  std::string exec_failure_;
  std::chrono::steady_clock::time_point started_at_;
};

// The fd number the child finds its control pipe on.
inline constexpr int kChildControlFd = 3;

// The launcher's own executable (for own-process components). Throws std::runtime_error naming it
// when it cannot be executed; `note` is set when it was deleted or replaced since the launcher
// started (the children then run the launcher's running image).
std::string launcher_executable(std::string& note);

}  // namespace semmap::launcher
