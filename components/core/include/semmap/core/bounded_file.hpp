#pragma once
// Opening an input file the way every reader must: a regular file (not a fifo, a device or a
// folder, which would block or never end), no larger than the limit, read or mapped whole. Errors
// are ParseError naming the file.

#include <cstdint>
#include <string>

#include "semmap/core/resource_limits.hpp"

namespace semmap {

// The size in bytes of a regular file. Throws ParseError when the path is missing, is not a
// regular file, or is larger than limits.max_file_bytes.
std::uint64_t checked_file_size(const std::string& path, const ResourceLimits& limits = default_resource_limits());

// The whole content of a regular file, checked as above first.
std::string read_bounded_file(const std::string& path, const ResourceLimits& limits = default_resource_limits());

// Throws ParseError(path, line, ...) when a count a file states exceeds the limit or cannot fit in
// the bytes left: `count` items of at least `min_item_bytes` each need count * min_item_bytes bytes.
void check_claimed_count(const std::string& path, std::size_t line, const char* what, std::uint64_t count,
                         std::uint64_t limit, std::uint64_t min_item_bytes, std::uint64_t bytes_left);

}  // namespace semmap
