#pragma once
// Runs a piece of code in a fork()ed child and reports how it ended and the child's peak resident
// memory (wait4's ru_maxrss), so that a test can assert that a hostile input is refused within a
// memory bound. RLIMIT_AS is not used: it breaks under AddressSanitizer, which reserves terabytes.
// The child reports its outcome (or the exception's message) through a pipe.

#include <sys/resource.h>
#include <sys/time.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <exception>
#include <functional>
#include <string>

namespace semmap::testing {

struct ChildOutcome {
  bool exited = false;         // false: killed by a signal
  int exit_code = -1;          // 0 returned normally, 1 threw (message in `message`)
  std::string message;         // what() of the exception the child threw
  std::uint64_t peak_rss_kb = 0;
  double wall_s = 0.0;

  bool threw() const { return exited && exit_code == 1; }
  double peak_rss_mb() const { return static_cast<double>(peak_rss_kb) / 1024.0; }
};

// `body` runs in the child; whatever it throws is caught there and its message sent back. A child
// still running after timeout_s is killed by SIGALRM (a hang fails the test instead of the suite).
inline ChildOutcome run_in_child(const std::function<void()>& body, unsigned timeout_s = 20) {
  ChildOutcome outcome;
  int fds[2];
  if (::pipe(fds) != 0) std::abort();
  const auto start = std::chrono::steady_clock::now();
  const pid_t pid = ::fork();
  if (pid < 0) std::abort();
  if (pid == 0) {
    ::close(fds[0]);
    ::alarm(timeout_s);
    int code = 0;
    std::string message;
    try {
      body();
    } catch (const std::exception& e) {
      code = 1;
      message = e.what();
    } catch (...) {
      code = 1;
      message = "unknown exception";
    }
    std::size_t done = 0;
    while (done < message.size()) {
      const ssize_t n = ::write(fds[1], message.data() + done, message.size() - done);
      if (n <= 0) break;
      done += static_cast<std::size_t>(n);
    }
    ::close(fds[1]);
    ::_exit(code);  // no atexit handlers or gtest teardown in the child
  }
  ::close(fds[1]);
  char buffer[4096];
  for (;;) {
    const ssize_t n = ::read(fds[0], buffer, sizeof(buffer));
    if (n <= 0) break;
    outcome.message.append(buffer, static_cast<std::size_t>(n));
  }
  ::close(fds[0]);
  int status = 0;
  struct rusage usage {};
  while (::wait4(pid, &status, 0, &usage) < 0) {
  }
  outcome.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  outcome.exited = WIFEXITED(status);
  outcome.exit_code = outcome.exited ? WEXITSTATUS(status) : -1;
  outcome.peak_rss_kb = static_cast<std::uint64_t>(usage.ru_maxrss);  // Linux: kilobytes
  return outcome;
}

}  // namespace semmap::testing
