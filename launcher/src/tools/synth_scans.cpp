// semmap synth-scans: the synthetic room's scan sequence as PCD files and ground_truth.tum.
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "semmap/core/pcd.hpp"
#include "semmap/core/synthetic_scans.hpp"
#include "semmap/core/tum.hpp"
#include "tool_outputs.hpp"
#include "tool.hpp"

namespace semmap::tools {
namespace {
int synth_scans(const std::string& out_dir, const semmap::SyntheticScanOptions& options) {
  if (auto error = options.Validate()) {
    std::cerr << "semmap synth-scans: --" << error->field << ": " << error->rule << "\n";
    return 2;
  }
  check_outputs({}, {{"--out", out_dir, true}});
  const semmap::SyntheticSequence sequence = semmap::make_synthetic_sequence(options);
  semmap::OutputStage stage(out_dir);  // every file appears at the end, or none
  for (std::size_t i = 0; i < sequence.scans.size(); ++i) {
    char name[32];
    std::snprintf(name, sizeof(name), "%06zu.pcd", i);
    semmap::write_pcd(stage.path(name), sequence.scans[i]);
  }
  semmap::write_tum(stage.path("ground_truth.tum"), sequence.T_map_sensor);
  stage.commit();
  std::cout << "wrote " << sequence.scans.size() << " scans (" << sequence.scans.front().size()
            << " points in the first) and ground_truth.tum to " << out_dir << "\n";
  return 0;
}

}  // namespace

Tool add_synth_scans(CLI::App& app) {
  auto* command = app.add_subcommand("synth-scans", "write the synthetic room's scan sequence as PCD files + ground_truth.tum");
  auto out_dir = std::make_shared<std::string>();
  auto options = std::make_shared<semmap::SyntheticScanOptions>();
  command->add_option("--out", *out_dir, "output directory")->required();
  command->add_option("--count", options->scan_count, "number of scans")->capture_default_str();
  command->add_option("--points-per-ring", options->points_per_ring, "azimuth steps per lidar ring")->capture_default_str();
  command->add_option("--rings", options->rings, "lidar rings")->capture_default_str();
  return {command, [=] { return synth_scans(*out_dir, *options); }};
}

}  // namespace semmap::tools
