#pragma once
// A read-only view of a whole file, memory-mapped: large inputs are parsed in place, and the page
// cache, not the heap, holds the bytes (a bounded footprint for the parse itself).

#include <cstddef>
#include <string>
#include <string_view>

namespace semmap {

class MappedFile {
 public:
  // Throws ParseError naming the file when it cannot be opened or mapped.
  explicit MappedFile(const std::string& path);
  ~MappedFile();
  MappedFile(const MappedFile&) = delete;
  MappedFile& operator=(const MappedFile&) = delete;

  std::string_view bytes() const { return {data_, size_}; }

 private:
  const char* data_ = nullptr;
  std::size_t size_ = 0;
};

}  // namespace semmap
