#pragma once
// Starts real semmap-launch processes for system tests: each on the test's own DDS domain, with
// its stderr captured to a file, and always reaped (killed if still running) on destruction.

#include <signal.h>
#include <sys/types.h>

#include <chrono>
#include <functional>
#include <string>
#include <vector>

namespace semmap::testing {

// A DDS domain for this test process and test case: distinct across processes running side by
// side (ctest -j) and across the tests of one process.
int unique_domain_id();

// A fresh, empty directory under the system temp directory.
std::string make_temp_dir(const std::string& tag);

std::string launcher_path();  // build/bin/semmap-launch

class LaunchedProcess {
 public:
  LaunchedProcess(std::vector<std::string> args, int domain_id, const std::string& log_path);
  ~LaunchedProcess();
  LaunchedProcess(const LaunchedProcess&) = delete;
  LaunchedProcess& operator=(const LaunchedProcess&) = delete;

  void signal(int signo) const;
  // Waits for the process to end; returns its exit code, or -signal, or nullopt-like 999 on timeout.
  int wait(std::chrono::milliseconds timeout);
  bool running();
  std::string log() const;
  pid_t pid() const { return pid_; }

 private:
  pid_t pid_ = -1;
  int exit_code_ = 999;
  std::string log_path_;
};

// One run of build/bin/semmap (an offline tool), stdout and stderr captured apart (the JSON is on
// stdout). exit_code: the exit status, -signal, or 999 on timeout (then it is killed).
struct ToolRun {
  int exit_code = 999;
  std::string out;  // stdout
  std::string err;  // stderr
};
ToolRun run_semmap(const std::vector<std::string>& args, const std::string& dir,
                   std::chrono::seconds timeout = std::chrono::seconds(120));

// Polls `predicate` every 20 ms until it holds or `timeout` passes.
bool eventually(const std::function<bool()>& predicate, std::chrono::milliseconds timeout);

std::string read_file(const std::string& path);
void write_file(const std::string& path, const std::string& text);
// Data lines (header excluded) of a CSV file; empty when the file does not exist yet.
std::vector<std::string> csv_rows(const std::string& path);

}  // namespace semmap::testing
