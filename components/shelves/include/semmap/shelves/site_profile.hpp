#pragma once
// A site profile (config/sites/NAME.yaml; docs/configuration.md, "Site profiles"): the shelf
// detector's options for one warehouse, strictly read. The pallet is required (it is the
// user's pick-slot); the rest defaults, and w_a and the pole spacing are estimated from the
// data when left out.

#include <string>

#include "semmap/core/config.hpp"
#include "semmap/shelves/shelf_detector.hpp"

namespace semmap::shelves {

struct SiteProfile {
  std::string name;
  ShelfOptions options;
};

inline void read_shelf_options(const config::Node& params, ShelfOptions& o) {
  const config::Node pallet = params.required_child("pallet");
  o.pallet_along_m = pallet.required<double>("along_m");
  o.pallet_depth_m = pallet.required<double>("depth_m");
  pallet.check(require_positive("along_m", o.pallet_along_m));
  pallet.check(require_positive("depth_m", o.pallet_depth_m));
  if (params.has("aisle_width_m")) o.aisle_width_m = params.required<double>("aisle_width_m");
  if (params.has("pole_spacing_m")) o.pole_spacing_m = params.required<double>("pole_spacing_m");
  o.poles.shape.radius_m = params.optional("radius_m", o.poles.shape.radius_m);
  o.poles.shape.line_threshold = params.optional("line_threshold", o.poles.shape.line_threshold);
  o.poles.min_pole_points = params.optional("min_pole_points", o.poles.min_pole_points);
  o.poles.h_min_m = params.optional("h_min_m", o.poles.h_min_m);
  o.poles.h_max_m = params.optional("h_max_m", o.poles.h_max_m);
  o.min_pole_height_m = params.optional("min_pole_height_m", o.min_pole_height_m);
  o.voxel_m = params.optional("voxel_m", o.voxel_m);
  o.pole_width_m = params.optional("pole_width_m", o.pole_width_m);
  o.min_rack_poles = params.optional("min_rack_poles", o.min_rack_poles);
  o.min_beam_share = params.optional("min_beam_share", o.min_beam_share);
  params.check(o.Validate());
}

// Throws config::ConfigError naming the file, line and key.
inline SiteProfile read_site_profile(const std::string& path) {
  const config::Node root = config::Node::load_file(path);
  SiteProfile site;
  site.name = root.required<std::string>("name");
  read_shelf_options(root, site.options);
  root.check_all_keys_used();
  return site;
}

}  // namespace semmap::shelves
