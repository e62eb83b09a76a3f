#include "child_process.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <climits>
#include <cstring>
#include <stdexcept>
#include <vector>

namespace semmap::launcher {

ChildProcess::ChildProcess(std::string full_name, std::string config_path)
    : full_name_(std::move(full_name)), config_path_(std::move(config_path)) {}

ChildProcess::~ChildProcess() {
  if (control_fd_ >= 0) ::close(control_fd_);
}

namespace {

constexpr const char* kSelfExe = "/proc/self/exe";
constexpr const char* kExecFailed = "EXEC-FAILED ";

}  // namespace

std::string launcher_executable(std::string& note) {
  note.clear();
  char exe[PATH_MAX];
  const ssize_t n = ::readlink(kSelfExe, exe, sizeof(exe) - 1);
  if (n <= 0) throw std::runtime_error(std::string("cannot find the launcher's own executable (") + kSelfExe + ": " +
                                       std::strerror(errno) + ")");
  exe[n] = '\0';
  std::string path = exe;
  const std::string deleted = " (deleted)";
  if (path.size() > deleted.size() && path.compare(path.size() - deleted.size(), deleted.size(), deleted) == 0) {
    path.resize(path.size() - deleted.size());
    note = path + " was deleted or replaced since the launcher started; own-process components run the launcher's "
                  "running build";
  }
  if (::access(kSelfExe, X_OK) != 0) {
    throw std::runtime_error("cannot execute the launcher's binary " + path + " for own-process components (" +
                             std::strerror(errno) + ")");
  }
  return path;
}

void ChildProcess::spawn() {
  std::string note;
  const std::string exe = launcher_executable(note);
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
  const std::string fd_text = std::to_string(kChildControlFd);
  // Everything the child needs is prepared before fork: after it, only exec-safe calls.
  std::vector<std::string> args = {exe, "--run-component", full_name_, "--control-fd", fd_text, config_path_};
  const std::string exec_failed_prefix = std::string(kExecFailed) + exe + ": ";
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t parent = ::getpid();

  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
  }
  if (pid == 0) {
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);  // never outlive the launcher
    if (::getppid() != parent) ::_exit(1);
    ::dup2(fds[1], kChildControlFd);     // dup2 clears close-on-exec on the copy
    sigset_t none;
    sigemptyset(&none);
    ::sigprocmask(SIG_SETMASK, &none, nullptr);
    ::execv(kSelfExe, argv.data());
    // Tell the parent why (only async-signal-safe calls here), so that it fails for good at once.
    const char* why = ::strerrordesc_np(errno);
    ssize_t ignored = ::write(kChildControlFd, exec_failed_prefix.data(), exec_failed_prefix.size());
    if (why) ignored = ::write(kChildControlFd, why, std::strlen(why));
    ignored = ::write(kChildControlFd, "\n", 1);
    (void)ignored;
    ::_exit(127);
  }
  ::close(fds[1]);
  if (control_fd_ >= 0) ::close(control_fd_);
  control_fd_ = fds[0];
  ::fcntl(control_fd_, F_SETFL, O_NONBLOCK);
  pid_ = pid;
  done_ = false;
  clean_exit_ = false;
  control_buffer_.clear();
  exec_failure_.clear();
  started_at_ = std::chrono::steady_clock::now();
}

bool ChildProcess::poll_done() {
  if (control_fd_ < 0) return done_;
  char buffer[256];
  ssize_t n;
  while ((n = ::read(control_fd_, buffer, sizeof(buffer))) > 0) control_buffer_.append(buffer, static_cast<std::size_t>(n));
  if (control_buffer_.find("DONE\n") != std::string::npos) done_ = true;
  if (exec_failure_.empty() && control_buffer_.rfind(kExecFailed, 0) == 0) {
    const std::size_t end = control_buffer_.find('\n');
    if (end != std::string::npos) exec_failure_ = "cannot execute " + control_buffer_.substr(std::strlen(kExecFailed), end - std::strlen(kExecFailed));
  }
  return done_;
}

void ChildProcess::signal(int signo) const {
  if (pid_ > 0) ::kill(pid_, signo);
}

std::string ChildProcess::on_exit(int wait_status) {
  poll_done();
  pid_ = -1;
  if (WIFEXITED(wait_status)) {
    clean_exit_ = WEXITSTATUS(wait_status) == 0;
    return "exited with code " + std::to_string(WEXITSTATUS(wait_status));
  }
  clean_exit_ = false;
  if (WIFSIGNALED(wait_status)) {
    const char* name = sigabbrev_np(WTERMSIG(wait_status));
    return std::string("killed by SIG") + (name ? name : std::to_string(WTERMSIG(wait_status)).c_str());
  }
  return "ended (status " + std::to_string(wait_status) + ")";
}

}  // namespace semmap::launcher
