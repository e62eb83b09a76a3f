#include "semmap/core/mapped_file.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstring>

#include "semmap/core/io_error.hpp"

namespace semmap {

MappedFile::MappedFile(const std::string& path, const ResourceLimits& limits) {
  // O_NONBLOCK: opening a fifo must not wait for a writer before fstat refuses it.
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) throw ParseError(path, 0, std::string("cannot open the file: ") + std::strerror(errno));
  struct stat info {};
  if (::fstat(fd, &info) != 0 || !S_ISREG(info.st_mode)) {
    ::close(fd);
    throw ParseError(path, 0, "not a regular file (a fifo, device or folder is refused)");
  }
  if (static_cast<std::uint64_t>(info.st_size) > limits.max_file_bytes) {
    ::close(fd);
    throw ParseError(path, 0, "the file has " + std::to_string(info.st_size) +
                                  " bytes, more than the limit max_file_bytes = " + std::to_string(limits.max_file_bytes) +
                                  " bytes");
  }
  size_ = static_cast<std::size_t>(info.st_size);
  if (size_ > 0) {
    // MAP_POPULATE maps every page up front: one pass instead of a page fault per 4 KiB.
    void* mapped = ::mmap(nullptr, size_, PROT_READ, MAP_PRIVATE | MAP_POPULATE, fd, 0);
    if (mapped == MAP_FAILED) {
      const int error = errno;
      ::close(fd);
      throw ParseError(path, 0, std::string("cannot map the file: ") + std::strerror(error));
    }
    ::madvise(mapped, size_, MADV_SEQUENTIAL);
    data_ = static_cast<const char*>(mapped);
  }
  ::close(fd);
}

MappedFile::~MappedFile() {
  if (data_ != nullptr) ::munmap(const_cast<char*>(data_), size_);
}

}  // namespace semmap
