// semmap shelves: racks and pick-slots found in a 3D map cloud (docs/methods/shelves.md), written
// as pick-slot JSON + GeoJSON (docs/formats.md) and, with --png, an overlay image.
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "semmap/core/pick_slots.hpp"
#include "semmap/shelves/shelves_render.hpp"
#include "semmap/shelves/site_profile.hpp"
#include "semmap/shelves/slot_edits.hpp"
#include "cloud_input.hpp"
#include "tool_outputs.hpp"
#include "tool.hpp"

namespace semmap::tools {
namespace {

struct ShelvesArgs {
  std::string cloud_path, site_path, out_path, png_path, edits_path;
  int png_size = 3000;
};

int run_shelves(const ShelvesArgs& args) {
  check_outputs({{"cloud", args.cloud_path}, {"--site", args.site_path}, {"--edits", args.edits_path}},
                {{"--out", args.out_path, false, {with_extension(args.out_path, ".geojson")}}, {"--png", args.png_path}});
  const shelves::SiteProfile site = shelves::read_site_profile(args.site_path);
  PointCloud cloud;
  if (!read_cloud(args.cloud_path, cloud)) {
    std::cerr << "semmap shelves: " << args.cloud_path << ": unknown point cloud kind (expected .pcd or .ply)\n";
    return 2;
  }
  std::optional<shelves::SlotEdits> edits;
  PickSlot edit_defaults;
  edit_defaults.along_m = site.options.pallet_along_m;
  edit_defaults.depth_m = site.options.pallet_depth_m;
  if (!args.edits_path.empty()) edits = shelves::read_slot_edits(args.edits_path, edit_defaults);
  std::cerr << "semmap shelves: " << cloud.size() << " points, site " << site.name << "\n";

  const shelves::ShelfDetection d = shelves::detect_shelves(cloud, site.options);
  for (const auto& note : d.notes) std::cerr << "semmap shelves: note: " << note << "\n";
  std::vector<PickSlot> slots = d.slots;
  if (edits) {
    const shelves::SlotEditOutcome applied = shelves::apply_slot_edits(std::move(slots), *edits);
    slots = applied.slots;
    std::printf("edits %s: %zu removed, %zu added\n", args.edits_path.c_str(), applied.removed, applied.added);
    for (const auto& u : applied.unmatched) std::cerr << "semmap shelves: " << args.edits_path << ": " << u << "\n";
  }
  write_output_file(args.out_path, [&](const std::string& path) { write_pick_slots(path, slots); });  // + .geojson
  if (!args.png_path.empty()) {
    write_output_file(args.png_path, [&](const std::string& path) { shelves::write_shelves_png(path, d, slots, args.png_size); });
  }

  std::printf("%zu racks, %zu pick-slots; %zu poles (%zu pole points of %zu in the band), pole spacing %.2f m%s, w_a %.2f m%s; %.2f s\n",
              d.racks.size(), slots.size(), d.poles, d.pole_points, d.points_in_band, d.pole_spacing_m,
              site.options.pole_spacing_m ? "" : " (estimated)", d.aisle_width_m,
              site.options.aisle_width_m ? "" : " (estimated)", d.time_ms / 1000.0);
  for (const auto& rack : d.racks) {
    std::printf("  %s at (%.2f, %.2f) m, yaw %.1f deg, %.2f x %.2f m, %s, open %s, %d bays of %.2f m, %zu poles, beams along %.0f %% of bays\n", rack.name.c_str(),
                rack.center_m.x(), rack.center_m.y(), rack.yaw_rad * 180.0 / M_PI, rack.length_m, rack.depth_m,
                rack.double_sided ? "double" : "single",
                rack.accessible_sides.empty() ? "none" : (rack.accessible_sides.size() == 2 ? "both" : rack.accessible_sides[0].c_str()),
                rack.bays, rack.pole_spacing_m, rack.poles_m.size(), 100 * rack.beam_share);
  }
  std::printf("wrote %s and its .geojson%s%s\n", args.out_path.c_str(), args.png_path.empty() ? "" : ", ",
              args.png_path.c_str());
  return 0;
}

}  // namespace

Tool add_shelves(CLI::App& app) {
  auto* command = app.add_subcommand("shelves", "find racks and pick-slots in a 3D map cloud (no training)");
  auto args = std::make_shared<ShelvesArgs>();
  command->add_option("cloud", args->cloud_path, "map cloud (.pcd or .ply, map frame), e.g. semmap map's map.pcd")->required();
  command->add_option("--site", args->site_path, "site profile, e.g. config/sites/coop.yaml")->required();
  command->add_option("--out", args->out_path, "pick-slot JSON to write (GeoJSON goes beside it)")->required();
  command->add_option("--png", args->png_path, "overlay image: slots by rack colour, other poles grey");
  command->add_option("--png-size", args->png_size, "the overlay's longest side at most this many pixels")->capture_default_str();
  command->add_option("--edits", args->edits_path, "YAML of staff corrections applied on top (docs/formats.md)");
  return {command, [=] { return run_shelves(*args); }};
}

}  // namespace semmap::tools
