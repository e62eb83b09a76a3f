#pragma once
// The storage options as config keys (docs/configuration.md, "storage"), strictly read: the
// storage component's params. Same names as StorageOptions' fields.

#include "semmap/core/config.hpp"
#include "semmap/storage/storage_finder.hpp"

namespace semmap::storage {

inline void read_storage_options(const config::Node& params, StorageOptions& o) {
  o.pallet_length_m = params.optional("pallet_length_m", o.pallet_length_m);
  o.pallet_width_m = params.optional("pallet_width_m", o.pallet_width_m);
  o.clearance_m = params.optional("clearance_m", o.clearance_m);
  o.busy_share = params.optional("busy_share", o.busy_share);
  o.slot_access_m = params.optional("slot_access_m", o.slot_access_m);
  o.min_region_area_m2 = params.optional("min_region_area_m2", o.min_region_area_m2);
  params.check(o.Validate());
}

}  // namespace semmap::storage
