// semmap info: a one-paragraph summary of a point cloud, a trajectory or a pose-graph file.
#include <cmath>
#include <filesystem>
#include <iostream>

#include "semmap/core/g2o.hpp"
#include "semmap/core/kitti.hpp"
#include "semmap/core/pcd.hpp"
#include "semmap/core/ply.hpp"
#include "semmap/core/tum.hpp"
#include "tool.hpp"

namespace semmap::tools {
namespace {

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
  if (ext == ".g2o") {
    const semmap::PoseGraph g = semmap::read_g2o(path);
    for (const std::string& warning : g.warnings) std::cerr << "semmap info: warning: " << warning << "\n";
    std::size_t fixed = 0, without_estimate = 0;
    for (const auto& v : g.vertices) {
      fixed += v.fixed ? 1 : 0;
      without_estimate += v.has_estimate ? 0 : 1;
    }
    std::cout << path << ": " << (g.kind == semmap::PoseGraph::Kind::kSE2 ? "2D" : "3D") << " pose graph, "
              << g.vertices.size() << " vertices (" << fixed << " fixed, " << without_estimate << " without estimate), "
              << g.edges.size() << " edges\n";
    return 0;
  }
  std::cerr << "semmap info: " << path << ": unknown file kind (.pcd, .ply, .bin, .tum, .txt or .g2o)\n";
  return 2;
}

}  // namespace

Tool add_info(CLI::App& app) {
  auto* command = app.add_subcommand("info", "summarise a point cloud (.pcd, .ply, KITTI .bin), a TUM trajectory or a g2o pose graph");
  auto path = std::make_shared<std::string>();
  command->add_option("file", *path, "the file")->required();
  return {command, [=] { return info(*path); }};
}

}  // namespace semmap::tools
