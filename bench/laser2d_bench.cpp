// 2D laser mapping on the CARMEN logs of ../shared/data/laser2d (intel, freiburg-079, aces, orebro,
// csail, fhw): semmap's
// mapping (lidar odometry + keyframe pose graph, SE(2)) with and without loop closure, beside
// scan-to-scan odometry with PCL's IterativeClosestPoint (2D estimation, relative poses chained, no
// loop closure) on the same scans in the same run. Input: the laser ranges and stamps only; the
// FLASER poses are the reference for the relative pose error (consecutive scans, and pairs 5 m of
// path apart) and the absolute trajectory error, each pose matched to the reference by scan order (the
// logs' stamps repeat: csail has two distinct stamps, orebro all 0). Writes the map pictures to DIR/NAME_METHOD.png
// (--out DIR, default /tmp/laser2d_bench), plus NAME_reference.png drawn with the reference poses.
//   laser2d_bench [--out DIR] [--only NAME] [--params FILE] [--no-peer]
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/registration/icp.h>
#include <pcl/registration/transformation_estimation_2D.h>

#include "semmap/core/carmen.hpp"
#include "semmap/core/cloud_filters.hpp"
#include "semmap/mapping/map_render.hpp"
#include "semmap/mapping/mapping_params.hpp"
#include "semmap/mapping/offline_mapper.hpp"
#include "semmap/mapping/scan_sources.hpp"
#include "semmap/mapping/trajectory_metrics.hpp"

namespace {

namespace fs = std::filesystem;
using semmap::PointCloud;
using semmap::Trajectory;
using Clock = std::chrono::steady_clock;

constexpr double kMaxRangeM = 50.0;  // as `semmap map --carmen`: readings >= 50 m are "no return"

double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

struct Row {
  std::string method;
  semmap::mapping::RelativeError rpe0, rpe5;
  double ate_rmse_m = 0.0;
  double seconds = 0.0;
  std::size_t scans = 0;
};

std::string params_file;  // --params: mapping options over the 2D defaults (semmap map's format)
bool run_peer = true;     // --no-peer skips PCL ICP (for tuning runs)

// Stamps replaced by the scan's index (1 s apart), so that the stamp association of the metrics
// matches poses by scan order: the logs' own stamps repeat.
Trajectory stamped_by_index(Trajectory poses, const std::vector<std::size_t>& indices) {
  for (std::size_t i = 0; i < poses.size(); ++i) poses[i].stamp_ns = static_cast<std::int64_t>(indices.at(i)) * 1'000'000'000;
  return poses;
}
std::vector<std::size_t> every_index(std::size_t n) {
  std::vector<std::size_t> indices(n);
  for (std::size_t i = 0; i < n; ++i) indices[i] = i;
  return indices;
}

Row evaluate(const std::string& method, const Trajectory& estimate, const Trajectory& reference, double seconds) {
  Row r;
  r.method = method;
  r.rpe0 = semmap::mapping::relative_pose_error(estimate, reference, 0.0);
  r.rpe5 = semmap::mapping::relative_pose_error(estimate, reference, 5.0);
  r.ate_rmse_m = semmap::mapping::absolute_trajectory_error(estimate, reference).translation_m.rmse;
  r.seconds = seconds;
  r.scans = estimate.size();
  return r;
}

// Scans placed by their poses (one per scan), voxel-filtered for the picture.
PointCloud map_from_poses(const std::vector<PointCloud>& scans, const Trajectory& poses) {
  PointCloud map;
  map.frame_id = "map";
  for (std::size_t i = 0; i < scans.size() && i < poses.size(); ++i) {
    semmap::append(map, semmap::transformed(scans[i], poses[i].T_frame_body, "map"));
  }
  return semmap::voxel_filter(map, 0.05);
}

// The peer: pcl::IterativeClosestPoint with the 2D (x, y, yaw) estimator, each scan to the previous
// one from the identity, relative poses chained.
Trajectory pcl_icp_odometry(const std::vector<PointCloud>& scans) {
  using PclCloud = pcl::PointCloud<pcl::PointXYZ>;
  auto to_pcl = [](const PointCloud& c) {
    PclCloud::Ptr out(new PclCloud);
    out->reserve(c.points.size());
    for (const auto& p : c.points) out->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
    return out;
  };
  pcl::IterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ> icp;
  icp.setTransformationEstimation(
      pcl::registration::TransformationEstimation2D<pcl::PointXYZ, pcl::PointXYZ>::Ptr(
          new pcl::registration::TransformationEstimation2D<pcl::PointXYZ, pcl::PointXYZ>));
  icp.setMaxCorrespondenceDistance(1.0);
  icp.setMaximumIterations(50);
  icp.setTransformationEpsilon(1e-8);
  icp.setEuclideanFitnessEpsilon(1e-6);

  Trajectory poses;
  poses.reserve(scans.size());
  Eigen::Isometry3d T_world = Eigen::Isometry3d::Identity();
  PclCloud::Ptr previous;
  for (const PointCloud& scan : scans) {
    PclCloud::Ptr current = to_pcl(scan);
    if (previous && current->size() >= 3 && previous->size() >= 3) {
      icp.setInputSource(current);
      icp.setInputTarget(previous);
      PclCloud aligned;
      icp.align(aligned);
      const Eigen::Matrix4d m = icp.getFinalTransformation().cast<double>();
      Eigen::Isometry3d T_prev_cur = Eigen::Isometry3d::Identity();
      if (m.allFinite()) {
        T_prev_cur.linear() = Eigen::Quaterniond(Eigen::Matrix3d(m.topLeftCorner<3, 3>())).normalized().toRotationMatrix();
        T_prev_cur.translation() = m.topRightCorner<3, 1>();
      }
      T_world = T_world * T_prev_cur;
    }
    if (current->size() >= 3) previous = current;
    poses.push_back({scan.stamp_ns, T_world});
  }
  return poses;
}

void print_row(const Row& r) {
  std::printf("| %-26s | %.3f / %.3f | %.2f | %.3f / %.3f | %.2f | %.3f | %.1f | %.0f |\n", r.method.c_str(),
              r.rpe0.translation_m.mean, r.rpe0.translation_m.rmse, r.rpe0.rotation_deg.mean, r.rpe5.translation_m.mean,
              r.rpe5.translation_m.rmse, r.rpe5.rotation_deg.mean, r.ate_rmse_m, r.seconds,
              r.seconds > 0 ? static_cast<double>(r.scans) / r.seconds : 0.0);
}

std::vector<semmap::mapping::LoopLine> loop_lines(const semmap::mapping::MappingResult& result) {
  std::vector<semmap::mapping::LoopLine> loops;
  for (const auto& a : result.loop_closure_attempts) {
    if (!a.accepted) continue;
    loops.push_back({result.keyframe_poses[a.old_keyframe].T_frame_body.translation(),
                     result.keyframe_poses[a.new_keyframe].T_frame_body.translation()});
  }
  return loops;
}

bool run_dataset(const fs::path& log_path, const std::string& name, const fs::path& out) {
  const semmap::CarmenLog log = semmap::read_carmen(log_path.string());
  const Trajectory reference = stamped_by_index(semmap::mapping::carmen_laser_poses(log), every_index(log.front_scans.size()));
  std::vector<PointCloud> scans;
  scans.reserve(log.front_scans.size());
  for (const auto& s : log.front_scans) scans.push_back(semmap::mapping::carmen_scan_cloud(s, kMaxRangeM));
  const auto source = semmap::mapping::open_carmen(log_path.string(), kMaxRangeM);

  std::printf("\n### %s: %zu FLASER scans, %zu beams, %.0f m of path\n\n", name.c_str(), scans.size(),
              log.front_scans.front().ranges_m.size(), [&] {
                double length = 0;
                for (std::size_t i = 1; i < reference.size(); ++i) {
                  length += (reference[i].T_frame_body.translation() - reference[i - 1].T_frame_body.translation()).norm();
                }
                return length;
              }());
  semmap::mapping::write_map_png((out / (name + "_reference.png")).string(), map_from_poses(scans, reference),
                                 reference, {}, {});

  std::vector<Row> rows;
  std::string notes;
  for (const bool loop_closure : {true, false}) {
    semmap::mapping::MappingOptions options = semmap::mapping::planar_laser_defaults();
    if (!params_file.empty()) semmap::mapping::read_mapping_params(params_file, options);
    options.graph.loop_closure.enabled = loop_closure;
    const auto start = Clock::now();
    const semmap::mapping::MappingResult result = semmap::mapping::run_mapping(*source, options);
    const double seconds = seconds_since(start);
    const std::string method = loop_closure ? "semmap (loop closure)" : "semmap (odometry + graph)";
    rows.push_back(evaluate(method, stamped_by_index(result.scan_poses, result.scan_input_indices), reference, seconds));
    const std::string png = name + (loop_closure ? "_semmap.png" : "_semmap_no_loop.png");
    semmap::mapping::write_map_png((out / png).string(), result.map, result.scan_poses, result.keyframe_poses,
                                   loop_lines(result));
    char line[512];
    std::snprintf(line, sizeof line, "%s: %zu keyframes, %zu scans not registered, %zu loop closures tried: %s\n",
                  method.c_str(), result.keyframe_poses.size(), result.scans_not_registered,
                  result.loop_closure_counts.candidates, result.loop_closure_counts.summary().c_str());
    notes += line;
    notes += method + ": odometry hypotheses: " + result.hypothesis_counts.summary() + "\n";
  }
  if (run_peer) {
    const auto start = Clock::now();
    const Trajectory icp = pcl_icp_odometry(scans);
    const double seconds = seconds_since(start);
    rows.push_back(evaluate("PCL ICP 2D scan-to-scan", stamped_by_index(icp, every_index(icp.size())), reference, seconds));
    semmap::mapping::write_map_png((out / (name + "_pcl_icp.png")).string(), map_from_poses(scans, icp), icp, {}, {});
  }

  std::printf("| method | RPE d0 trans mean / rmse (m) | RPE d0 rot mean (deg) | RPE 5 m trans mean / rmse (m) | "
              "RPE 5 m rot mean (deg) | ATE rmse (m) | time (s) | scans/s |\n");
  std::printf("|---|---|---|---|---|---|---|---|\n");
  for (const Row& r : rows) print_row(r);
  std::printf("\n%s", notes.c_str());
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  fs::path out = "/tmp/laser2d_bench";
  std::string only;
  for (int i = 1; i < argc; ++i) {
    const std::string_view a = argv[i];
    if (a == "--out" && i + 1 < argc) {
      out = argv[++i];
    } else if (a == "--only" && i + 1 < argc) {
      only = argv[++i];
    } else if (a == "--params" && i + 1 < argc) {
      params_file = argv[++i];
    } else if (a == "--no-peer") {
      run_peer = false;
    } else {
      std::printf("usage: laser2d_bench [--out DIR] [--only intel|freiburg-079|aces|orebro|csail|fhw] [--params FILE] [--no-peer]\n");
      return 2;
    }
  }
  const fs::path data = fs::path(SEMMAP_SOURCE_DIR) / ".." / "shared" / "data" / "laser2d";
  if (!fs::exists(data / "intel-corrected.log.gz")) {
    std::printf("laser2d_bench: skipped, real data absent (%s not found)\n", (data / "intel-corrected.log.gz").string().c_str());
    return 0;
  }
  fs::create_directories(out);
  std::printf("laser2d_bench: CARMEN logs from %s (laser ranges and stamps only; FLASER poses = reference)\n",
              data.string().c_str());
  const auto start = Clock::now();
  for (const std::string name : {"intel", "freiburg-079", "aces", "orebro", "csail", "fhw"}) {
    if (!only.empty() && only != name) continue;
    const fs::path log = data / (name + "-corrected.log.gz");
    if (!fs::exists(log)) {
      std::printf("\n### %s: skipped, %s not found\n", name.c_str(), log.string().c_str());
      continue;
    }
    run_dataset(log, name, out);
  }
  std::printf("\nmaps: %s/NAME_{semmap,semmap_no_loop,pcl_icp,reference}.png; total %.1f s\n",
              out.string().c_str(), seconds_since(start));
  return 0;
}
