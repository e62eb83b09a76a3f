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
  o.open_floor_width_m = params.optional("open_floor_width_m", o.open_floor_width_m);
  o.path_clearance_m = params.optional("path_clearance_m", o.path_clearance_m);
  o.robot_radius_m = params.optional("robot_radius_m", o.robot_radius_m);
  o.min_cut_off_area_m2 = params.optional("min_cut_off_area_m2", o.min_cut_off_area_m2);
  o.reachability_tile_m = params.optional("reachability_tile_m", o.reachability_tile_m);
  params.check(o.Validate());
}

}  // namespace semmap::storage
