#pragma once
// A read-only view of a whole file, memory-mapped: large inputs are parsed in place, and the page
// cache, not the heap, holds the bytes (a bounded footprint for the parse itself).

#include <cstddef>
#include <string>
#include <string_view>

#include "semmap/core/resource_limits.hpp"

namespace semmap {

class MappedFile {
 public:
  // Throws ParseError naming the file when it cannot be opened or mapped, is not a regular file
  // (a fifo, device or folder), or is larger than limits.max_file_bytes.
  explicit MappedFile(const std::string& path, const ResourceLimits& limits = default_resource_limits());
  ~MappedFile();
  MappedFile(const MappedFile&) = delete;
  MappedFile& operator=(const MappedFile&) = delete;

  std::string_view bytes() const { return {data_, size_}; }

 private:
  const char* data_ = nullptr;
  std::size_t size_ = 0;
};

}  // namespace semmap
