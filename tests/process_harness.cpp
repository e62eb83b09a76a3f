#include "process_harness.hpp"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace semmap::testing {

int unique_domain_id() {
  static std::atomic<int> counter{0};
  // Domains 10..229: spread by pid so parallel test processes do not meet.
  return 10 + static_cast<int>((getpid() * 13 + counter++ * 101) % 220);
}

std::string make_temp_dir(const std::string& tag) {
  static std::atomic<int> counter{0};
  const auto dir = std::filesystem::temp_directory_path() /
                   ("semmap_system_" + tag + "_" + std::to_string(getpid()) + "_" + std::to_string(counter++));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

std::string launcher_path() { return std::string(SEMMAP_BINARY_DIR) + "/bin/semmap-launch"; }

LaunchedProcess::LaunchedProcess(std::vector<std::string> args, int domain_id, const std::string& log_path)
    : log_path_(log_path) {
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const std::string domain = "SEMMAP_DOMAIN_ID=" + std::to_string(domain_id);
  pid_ = fork();
  if (pid_ < 0) throw std::runtime_error("fork failed");
  if (pid_ == 0) {
    const int fd = open(log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(fd, STDERR_FILENO);
    dup2(fd, STDOUT_FILENO);
    putenv(const_cast<char*>(domain.c_str()));
    setpgid(0, 0);  // its own group, so cleanup reaches the children it starts
    execv(argv[0], argv.data());
    _exit(127);
  }
}

LaunchedProcess::~LaunchedProcess() {
  if (running()) {
    kill(-pid_, SIGKILL);
    wait(std::chrono::seconds(5));
  }
}

void LaunchedProcess::signal(int signo) const { kill(pid_, signo); }

bool LaunchedProcess::running() {
  if (exit_code_ != 999) return false;
  int status = 0;
  const pid_t r = waitpid(pid_, &status, WNOHANG);
  if (r == pid_) {
    exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
    return false;
  }
  return true;
}

int LaunchedProcess::wait(std::chrono::milliseconds timeout) {
  eventually([this] { return !running(); }, timeout);
  return exit_code_;
}

std::string LaunchedProcess::log() const { return read_file(log_path_); }

bool eventually(const std::function<bool()>& predicate, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!predicate()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return true;
}

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

void write_file(const std::string& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
}

std::vector<std::string> csv_rows(const std::string& path) {
  const std::string text = read_file(path);
  std::vector<std::string> rows;
  std::size_t start = text.find('\n');  // skip the header
  if (start == std::string::npos) return rows;
  ++start;
  // Only lines ending in a newline count: a running recorder may be half way through the last.
  for (std::size_t end; (end = text.find('\n', start)) != std::string::npos; start = end + 1) {
    if (end > start) rows.push_back(text.substr(start, end - start));
  }
  return rows;
}

ToolRun run_semmap(const std::vector<std::string>& args, const std::string& dir, std::chrono::seconds timeout) {
  std::vector<std::string> argv_s = {std::string(SEMMAP_BINARY_DIR) + "/bin/semmap"};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  const std::string out_path = dir + "/tool.stdout", err_path = dir + "/tool.stderr";
  const pid_t pid = fork();
  if (pid == 0) {
    const int out = open(out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int err = open(err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (out < 0 || err < 0) _exit(127);
    dup2(out, STDOUT_FILENO);
    dup2(err, STDERR_FILENO);
    std::vector<char*> argv;
    for (auto& a : argv_s) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    _exit(127);
  }
  ToolRun run;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  int status = 0;
  for (;;) {
    const pid_t done = waitpid(pid, &status, WNOHANG);
    if (done == pid) {
      run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
      break;
    }
    if (std::chrono::steady_clock::now() > deadline) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  run.out = read_file(out_path);
  run.err = read_file(err_path);
  return run;
}


}  // namespace semmap::testing
