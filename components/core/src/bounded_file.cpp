#include "semmap/core/bounded_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "semmap/core/io_error.hpp"

namespace semmap {
namespace {

std::string bytes_text(std::uint64_t bytes) { return std::to_string(bytes) + " bytes"; }

// fstat of an open descriptor, so that the file checked is the file read.
std::uint64_t checked_size(int fd, const std::string& path, const ResourceLimits& limits) {
  struct stat info {};
  if (::fstat(fd, &info) != 0) throw ParseError(path, 0, std::string("cannot stat the file: ") + std::strerror(errno));
  if (!S_ISREG(info.st_mode)) throw ParseError(path, 0, "not a regular file (a fifo, device or folder is refused)");
  const auto size = static_cast<std::uint64_t>(info.st_size);
  if (size > limits.max_file_bytes) {
    throw ParseError(path, 0, "the file has " + bytes_text(size) + ", more than the limit max_file_bytes = " +
                                  bytes_text(limits.max_file_bytes));
  }
  return size;
}

class Descriptor {
 public:
  explicit Descriptor(const std::string& path) {
    // O_NONBLOCK: opening a fifo for reading must not wait for a writer before fstat refuses it.
    fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
    if (fd_ < 0) throw ParseError(path, 0, std::string("cannot open the file: ") + std::strerror(errno));
  }
  ~Descriptor() { ::close(fd_); }
  Descriptor(const Descriptor&) = delete;
  Descriptor& operator=(const Descriptor&) = delete;
  int get() const { return fd_; }

 private:
  int fd_ = -1;
};

}  // namespace

std::uint64_t checked_file_size(const std::string& path, const ResourceLimits& limits) {
  Descriptor fd(path);
  return checked_size(fd.get(), path, limits);
}

std::string read_bounded_file(const std::string& path, const ResourceLimits& limits) {
  Descriptor fd(path);
  const std::uint64_t size = checked_size(fd.get(), path, limits);
  std::string text(static_cast<std::size_t>(size), '\0');
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::read(fd.get(), text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw ParseError(path, 0, std::string("read failed: ") + std::strerror(errno));
    if (n == 0) break;  // the file shrank while being read: take what is there
    done += static_cast<std::size_t>(n);
  }
  text.resize(done);
  return text;
}

void check_claimed_count(const std::string& path, std::size_t line, const char* what, std::uint64_t count,
                         std::uint64_t limit, std::uint64_t min_item_bytes, std::uint64_t bytes_left) {
  if (count > limit) {
    throw ParseError(path, line, std::string("claims ") + std::to_string(count) + " " + what +
                                     ", more than the limit of " + std::to_string(limit));
  }
  if (min_item_bytes > 0 && count > bytes_left / min_item_bytes) {
    throw ParseError(path, line, std::string("claims ") + std::to_string(count) + " " + what + " of at least " +
                                     std::to_string(min_item_bytes) + " bytes each, but only " +
                                     std::to_string(bytes_left) + " bytes follow");
  }
}

}  // namespace semmap
