#pragma once
// Lidar odometry that keeps several hypotheses where one scan cannot decide (2D lasers without
// wheel odometry). A corridor whose doors repeat, a junction turned by 90 deg or a robot standing
// in a crowd gives a correlative search two poses that score nearly alike; the greedy odometry
// takes the better by a hair and every later scan is matched against a local map built on it. Here
// each such pose starts a branch (a copy of the LidarOdometry, sharing its local map until it adds
// a keyframe), every branch registers the following scans, and the branch whose scans keep matching
// best wins: a multiple-hypothesis tracker with N-scan pruning (Reid 1979) over scan-to-map
// registration. Steps are handed out once every surviving branch agrees on them, or, at the
// latest, decision_lag_scans scans later, when the best branch decides alone. With one branch (no
// ambiguity, or max_hypotheses 1) a step is handed out at once and is the LidarOdometry's own.

#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <vector>

#include "semmap/core/options.hpp"
#include "semmap/odometry/lidar_odometry.hpp"

namespace semmap::odometry {

struct MultiHypothesisOptions {
  int max_hypotheses = 1;  // branches kept at once; 1: the greedy LidarOdometry
  // Answers of the correlative search looked at per branch and scan, and how far apart they must be.
  CorrelativeCandidateOptions candidates = [] {
    CorrelativeCandidateOptions c;
    c.count = 2;
    return c;
  }();
  // A second answer starts a branch when its objective (mean likelihood per point less the guess
  // penalty) is within this of the best answer's.
  double branch_margin = 0.05;
  // A branch whose summed objective falls this far behind the best branch's is dropped.
  double prune_margin = 0.3;
  int decision_lag_scans = 8;  // scans a step may stay undecided
  // Branches that end within this of a better one's pose are the same hypothesis (m, rad).
  double merge_distance_m = 0.3;
  double merge_angle_rad = 0.09;
  std::optional<OptionError> Validate() const;
};

// A step handed out: the scan's index in the order process() saw it, and what the odometry made of it.
struct DecidedStep {
  std::size_t scan_index = 0;
  OdometryStep step;
};

struct MultiHypothesisCounts {
  std::size_t branches = 0;  // second answers that started a branch
  std::size_t decided_by_lag = 0;  // steps decided by the best branch alone, others dropped
  std::size_t overturned = 0;  // steps handed out from a branch that was not the greedy choice
  std::size_t most_hypotheses = 0;
  std::string summary() const;  // one line
};

class MultiHypothesisOdometry {
 public:
  // Throws std::invalid_argument naming the field when an options' Validate() fails.
  MultiHypothesisOdometry(const LidarOdometryOptions& odometry, const MultiHypothesisOptions& options);

  // One scan, in stamp order; the steps decided by it (0, 1 or several, in scan order).
  std::vector<DecidedStep> process(const PointCloud& scan_sensor,
                                   const std::optional<Eigen::Isometry3d>& wheel_T_odom_sensor = std::nullopt);
  // After the last scan: the best branch's undecided steps.
  std::vector<DecidedStep> finish();

  // The best branch's estimate of the newest scan (undecided while hypotheses > 1).
  const Eigen::Isometry3d& T_odom_sensor_latest() const { return latest_; }
  std::size_t hypotheses() const { return branches_.size(); }
  const MultiHypothesisCounts& counts() const { return counts_; }
  std::size_t keyframe_count() const;  // of the best branch

 private:
  struct Pending {
    std::uint64_t id = 0;  // shared by the branches that descend from the same choice
    bool greedy = true;    // the search's best answer in its parent branch
    DecidedStep decided;
  };
  struct Branch {
    LidarOdometry odometry;
    double objective = 0.0;  // summed over its scans
    std::deque<Pending> pending;
  };
  std::vector<Branch> expand(const PointCloud& scan_sensor, const std::optional<Eigen::Isometry3d>& wheel_T_odom_sensor);
  void keep_best(std::vector<Branch>& children);
  std::vector<DecidedStep> decide();

  MultiHypothesisOptions options_;
  std::vector<Branch> branches_;
  std::size_t next_scan_ = 0;
  std::uint64_t next_id_ = 0;
  Eigen::Isometry3d latest_ = Eigen::Isometry3d::Identity();
  MultiHypothesisCounts counts_;
};

}  // namespace semmap::odometry
