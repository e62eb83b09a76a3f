#include "semmap/core/resource_limits.hpp"

namespace semmap {
namespace {
ResourceLimits& process_limits() {
  static ResourceLimits limits;
  return limits;
}
}  // namespace

const ResourceLimits& default_resource_limits() { return process_limits(); }

void set_default_resource_limits(const ResourceLimits& limits) { process_limits() = limits; }

std::optional<OptionError> ResourceLimits::Validate() const {
  if (auto e = require_positive("max_file_bytes", max_file_bytes)) return e;
  if (auto e = require_positive("max_decompressed_bytes", max_decompressed_bytes)) return e;
  if (auto e = require_positive("max_grid_cells", max_grid_cells)) return e;
  if (auto e = require_positive("max_cloud_points", max_cloud_points)) return e;
  if (auto e = require_positive("max_elements", max_elements)) return e;
  return std::nullopt;
}

}  // namespace semmap
