// semmap: the offline tools, one subcommand per capability, for users with recorded data and no DDS.
#include <CLI/CLI.hpp>

#include <filesystem>
#include <iostream>

#include "semmap/core/io_error.hpp"
#include "semmap/core/kitti.hpp"
#include "semmap/core/pcd.hpp"
#include "semmap/core/ply.hpp"
#include "semmap/core/synthetic_scans.hpp"
#include "semmap/core/tum.hpp"

namespace {

int synth_scans(const std::string& out_dir, const semmap::SyntheticScanOptions& options) {
  if (auto error = options.Validate()) {
    std::cerr << "semmap synth-scans: --" << error->field << ": " << error->rule << "\n";
    return 2;
  }
  std::filesystem::create_directories(out_dir);
  const semmap::SyntheticSequence sequence = semmap::make_synthetic_sequence(options);
  for (std::size_t i = 0; i < sequence.scans.size(); ++i) {
    char name[32];
    std::snprintf(name, sizeof(name), "/%06zu.pcd", i);
    semmap::write_pcd(out_dir + name, sequence.scans[i]);
  }
  semmap::write_tum(out_dir + "/ground_truth.tum", sequence.T_map_sensor);
  std::cout << "wrote " << sequence.scans.size() << " scans (" << sequence.scans.front().size()
            << " points in the first) and ground_truth.tum to " << out_dir << "\n";
  return 0;
}

int info(const std::string& path) {
  const std::string ext = std::filesystem::path(path).extension().string();
  if (ext == ".pcd" || ext == ".bin" || ext == ".ply") {
    const semmap::PointCloud cloud = ext == ".pcd"   ? semmap::read_pcd(path)
                                     : ext == ".ply" ? semmap::read_ply(path)
                                                     : semmap::read_kitti_bin(path);
    Eigen::Vector3f lo = Eigen::Vector3f::Constant(INFINITY), hi = Eigen::Vector3f::Constant(-INFINITY);
    std::size_t finite = 0;
    for (const auto& p : cloud.points) {
      if (!p.allFinite()) continue;
      ++finite;
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    std::cout << path << ": " << cloud.size() << " points (" << finite << " finite), intensity "
              << (cloud.has_intensity() ? "yes" : "no") << "\n";
    if (finite > 0) {
      std::cout << "  bounds x [" << lo.x() << ", " << hi.x() << "] y [" << lo.y() << ", " << hi.y() << "] z ["
                << lo.z() << ", " << hi.z() << "] m\n";
    }
    return 0;
  }
  if (ext == ".tum" || ext == ".txt") {
    const semmap::Trajectory t = semmap::read_tum(path);
    double length = 0;
    for (std::size_t i = 1; i < t.size(); ++i) {
      length += (t[i].T_frame_body.translation() - t[i - 1].T_frame_body.translation()).norm();
    }
    std::cout << path << ": " << t.size() << " poses, path length " << length << " m";
    if (t.size() > 1) std::cout << ", " << (t.back().stamp_ns - t.front().stamp_ns) * 1e-9 << " s";
    std::cout << "\n";
    return 0;
  }
  std::cerr << "semmap info: " << path << ": unknown file kind (.pcd, .ply, .bin, .tum or .txt)\n";
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"semmap: unsupervised semantic mapping for warehouse robot fleets (offline tools)"};
  app.require_subcommand(1);

  auto* synth = app.add_subcommand("synth-scans", "write the synthetic room's scan sequence as PCD files + ground_truth.tum");
  std::string out_dir;
  semmap::SyntheticScanOptions synth_options;
  synth->add_option("--out", out_dir, "output directory")->required();
  synth->add_option("--count", synth_options.scan_count, "number of scans")->capture_default_str();
  synth->add_option("--points-per-ring", synth_options.points_per_ring, "azimuth steps per lidar ring")->capture_default_str();
  synth->add_option("--rings", synth_options.rings, "lidar rings")->capture_default_str();

  auto* info_cmd = app.add_subcommand("info", "summarise a point cloud (.pcd, .ply, KITTI .bin) or a TUM trajectory");
  std::string info_path;
  info_cmd->add_option("file", info_path, "the file")->required();

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  try {
    if (*synth) return synth_scans(out_dir, synth_options);
    if (*info_cmd) return info(info_path);
  } catch (const semmap::ParseError& e) {
    std::cerr << "semmap: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "semmap: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
