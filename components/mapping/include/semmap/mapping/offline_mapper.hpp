#pragma once
// Lidar odometry and the keyframe pose graph run back to back over recorded scans: what `semmap
// map` does, and what the odometry and pose_graph components do over DDS.

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "semmap/core/g2o.hpp"
#include "semmap/core/pose.hpp"
#include "semmap/mapping/scan_sources.hpp"
#include "semmap/odometry/lidar_odometry.hpp"
#include "semmap/odometry/multi_hypothesis_odometry.hpp"
#include "semmap/pose_graph/keyframe_graph.hpp"

namespace semmap::mapping {

struct MappingOptions {
  odometry::LidarOdometryOptions odometry;
  odometry::MultiHypothesisOptions hypotheses;  // max_hypotheses 1: the greedy odometry
  pose_graph::KeyframeGraphOptions graph;
  double map_voxel_m = 0.1;  // m, the map cloud's voxel filter (0: every keyframe point)
  std::optional<OptionError> Validate() const;
};

// Defaults for 2D laser scans (CARMEN): SE(2) registration and graph, cells of 3 points, no voxel
// filter (a 180-beam scan is sparse already).
MappingOptions planar_laser_defaults();

struct MappingResult {
  // T_map_sensor of every scan from the first one with points on: its keyframe's optimised pose
  // times the odometry increment since that keyframe.
  Trajectory scan_poses;
  // Which input scan (its index in the order given to the mapper) each scan_poses entry is: for
  // matching poses by order where stamps repeat (real logs: csail's 406 scans carry two stamps).
  std::vector<std::size_t> scan_input_indices;
  Trajectory odometry_poses;  // T_odom_sensor of every scan, lidar odometry only
  Trajectory keyframe_poses;  // T_map_sensor of every keyframe, optimised
  std::vector<PointCloud> keyframe_clouds;  // every keyframe's cloud, sensor frame (for occupancy)
  PoseGraph graph;
  PointCloud map;             // map frame
  std::vector<pose_graph::LoopClosureAttempt> loop_closure_attempts;
  std::size_t scans = 0;                 // given to the mapper
  std::size_t scans_not_registered = 0;  // prediction kept (no points, no overlap)
  std::size_t loop_closures = 0;         // accepted
  pose_graph::LoopClosureCounts loop_closure_counts;  // accepted, rejected by each check, disabled
  // 2D correlative matching: the scans whose match scored lowest (input index, mean raster value
  // per point), lowest first, at most 5, and how many scored below kWeakMatchScore; D2D
  // refinements dropped for scoring worse than the match. Where the map is most likely wrong.
  static constexpr double kWeakMatchScore = 0.5;
  std::vector<std::pair<std::size_t, double>> weakest_matches;
  std::size_t weak_matches = 0;
  std::size_t d2d_rejected = 0;
  odometry::MultiHypothesisCounts hypothesis_counts;  // branches, steps decided by lag, overturned
  double odometry_ms_total = 0.0;
  double graph_ms_total = 0.0;
};

class OfflineMapper {
 public:
  // Throws std::invalid_argument naming the field when options.Validate() fails.
  explicit OfflineMapper(const MappingOptions& options);
  void add(const ScanInput& input);
  // Final poses, graph and map cloud (the odometry's undecided steps are decided first).
  MappingResult finish();

 private:
  struct ScanRecord {
    std::int64_t stamp_ns = 0;
    std::size_t input_index = 0;               // order given to the mapper
    std::size_t keyframe = 0;                  // the latest keyframe when the scan was registered
    Eigen::Isometry3d T_keyframe_sensor = Eigen::Isometry3d::Identity();
    Eigen::Isometry3d T_odom_sensor = Eigen::Isometry3d::Identity();
  };
  void add_decided(const odometry::DecidedStep& decided);

  MappingOptions options_;
  odometry::MultiHypothesisOdometry odometry_;
  pose_graph::KeyframeGraph graph_;
  std::vector<ScanRecord> scans_;
  std::vector<pose_graph::LoopClosureAttempt> attempts_;
  std::vector<std::pair<std::size_t, double>> match_scores_;  // input index, score (2D correlative)
  std::size_t d2d_rejected_ = 0;
  std::size_t scans_added_ = 0;
  std::size_t not_registered_ = 0;
  double odometry_ms_ = 0.0;
  double graph_ms_ = 0.0;
};

// Runs every scan of the source; progress(i, n) after each.
MappingResult run_mapping(const ScanSource& source, const MappingOptions& options,
                          const std::function<void(std::size_t, std::size_t)>& progress = {});

}  // namespace semmap::mapping
