#pragma once
// How much one input may make semmap allocate: the largest file, decompressed stream, grid, cloud
// and element count that a reader or a DDS sample may claim. Every count a file or sample states
// is checked against these (and against the bytes really present) before anything is allocated,
// so a 200-byte file cannot ask for 4 GB. The defaults fit the largest real warehouse maps with a
// wide margin; a config raises them (docs/security.md).

#include <cstdint>
#include <optional>

#include "semmap/core/options.hpp"

namespace semmap {

struct ResourceLimits {
  std::uint64_t max_file_bytes = 8ull << 30;          // bytes: the largest input file read (8 GiB)
  std::uint64_t max_decompressed_bytes = 8ull << 30;  // bytes: the most one compressed input may expand to
  std::uint64_t max_grid_cells = 100'000'000;         // cells of one 2D grid (500 m x 500 m at 5 cm)
  std::uint64_t max_cloud_points = 100'000'000;       // points of one cloud
  std::uint64_t max_elements = 100'000'000;           // rows, vertices, edges, tracks of one file or sample

  std::optional<OptionError> Validate() const;
};

// The limits readers, algorithms and DDS readers use when the caller passes none: the defaults
// above, or what the program set at start from its config (`limits:`) or `semmap --limits`.
const ResourceLimits& default_resource_limits();
// Sets them for the whole process. Call once at start, before any thread reads them.
void set_default_resource_limits(const ResourceLimits& limits);

}  // namespace semmap
