#pragma once
// The incremental keyframe pose graph of the mapping (seed §2): keyframes are nodes, consecutive
// keyframes are joined by odometry edges carrying the registration covariance, and loop closures
// are searched for every new keyframe:
//   candidates: older keyframes within search_radius_m of it (current estimates) that are at least
//   min_keyframe_separation keyframes back along the graph, nearest first;
//   each is registered coarse to fine with D2D-NDT from the current relative estimate and passes
//   when it converged, the clouds overlap by at least min_overlap and the correction it implies is
//   below max_correction_m / max_correction_rad;
//   verification (verify_consistency, off by default): a passing candidate enters the graph only once another one,
//   between keyframes near both of its ends (within consistency_window), closes the cycle
//   loop_1 * odometry * loop_2^-1 * odometry within consistency_sigma of the cycle's covariance
//   (pairwise consistency, as in PCM, Mangelson et al. ICRA 2018). Until then it waits; one that
//   finds no partner within the window is rejected.
// Global search (planar graphs): a new keyframe that no candidate above connected is also matched
// against the submap around an old keyframe within search_radius_m + drift_fraction x (path along
// the graph between them), capped, by the exact correlative search over that window and every yaw;
// the match enters when it scores high, clearly beats every pose more than ambiguity_exclusion_m
// away, survives D2D's refinement and has a consistent partner, and it keeps its full weight
// through the optimisation that applies it.
// When a loop closure is accepted, the whole graph is re-optimised with Ceres from the current
// estimates. Dynamic covariance scaling (Agarwal et al. ICRA 2013) by iterative reweighting: each
// loop edge's information is scaled by s^2, s = min(1, 2 phi / (phi + chi2)) at the last optimum,
// and the graph re-optimised until the scales settle, so a wrong loop that passed every check is
// switched off rather than bending the map. Between loop closures new keyframes are chained on the
// optimised poses.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "semmap/core/g2o.hpp"
#include "semmap/core/keyframe.hpp"
#include "semmap/core/options.hpp"
#include "semmap/pose_graph/pose_graph_optimizer.hpp"
#include "semmap/registration/correlative_2d.hpp"
#include "semmap/registration/d2d_registration.hpp"

namespace semmap::pose_graph {

struct LoopClosureOptions {
  bool enabled = true;
  // m, between the keyframes' current estimates: wider than a warehouse aisle (~5 m), so a
  // neighbouring aisle seen over and through the racks is a candidate too.
  double search_radius_m = 7.0;
  int min_keyframe_separation = 20; // keyframes along the graph (~20 m at 1 m per keyframe)
  int max_candidates = 2;           // registered per new keyframe, nearest first
  RegistrationOptions registration = [] {
    RegistrationOptions r;
    r.resolutions_m = {4.0, 2.0, 1.0, 0.5};  // one level coarser than odometry: the guess is worse
    return r;
  }();
  // Fraction of the new keyframe's voxels that land on the old one's: 0.3 accepts the neighbouring
  // aisle (measured 0.36-0.43 there in the simulated Coop warehouse) and rejects mere proximity.
  double min_overlap = 0.3;
  double overlap_voxel_m = 0.5;     // m, voxel of that overlap test
  // m: a larger jump is more likely a wrong match than drift. Warehouse racks repeat every bay
  // (1.8-3 m): a registration that slid by one bay looks as good as the right one, and 3 m let
  // such loops through on coop_like (trajectory 1.1-2.4 m RMS off against 0.04 m without loop
  // closure). 3D lidar odometry drifts far less than a bay between revisits.
  double max_correction_m = 1.0;
  double max_correction_rad = 0.35; // rad (20 deg)
  // Floors on the loop edge's standard deviations (m, rad), as for odometry edges.
  double sigma_min_translation_m = 0.05;
  double sigma_min_rotation_rad = 0.005;

  // Pairwise consistency. A wrong match (a corridor's repeated structure, a twin room) converges and
  // overlaps as well as a right one; two independent registrations of different keyframes rarely
  // agree on the same wrong offset, and the odometry between them is short and exact enough to
  // tell. Off by default: on intel with the odometry of 2026-12-21 it took the ATE from 0.081 to
  // 0.49 m together with dcs (0.15 m with Huber instead), freiburg-079 0.076 -> 0.075 m
  // (docs/methods/mapping.md, "How loops are verified and rejected").
  bool verify_consistency = false;
  // Keyframes: a partner's ends lie within this many keyframes of the candidate's (both ends), and a
  // candidate waits at most this many new keyframes for one.
  int consistency_window = 5;
  // The cycle's Mahalanobis distance may be at most the chi2 quantile of this many normal sigmas
  // (Wilson-Hilferty; over x, y, yaw for planar graphs, 6 dof otherwise).
  double consistency_sigma = 3.0;
  // Keyframes: the new ends of two partners are at least this far apart. Neighbouring keyframes see
  // nearly the same, so their registrations fail alike and agree: on freiburg-079 six wrong global
  // loops entered in pairs of consecutive keyframes with 1, none with 2 (intel 0.082 -> 0.082 m).
  int consistency_min_gap = 2;

  // Dynamic covariance scaling of loop edges (false: a Huber loss instead, optimizer.huber_delta).
  bool dcs = true;
  double dcs_phi = 1.0;           // chi2 at which s is 2/3; Agarwal et al.'s value
  int dcs_max_rounds = 4;         // optimisations per accepted loop closure at most
  double dcs_scale_tolerance = 0.05;  // stop when no scale changed by more than this
  // An edge whose scale is below this counts as disabled by the optimiser (it stays in the graph
  // with its scale; its information is ~1 % of the measured one at 0.1).
  double dcs_disabled_scale = 0.1;

  // Global search (planar graphs only). Odometry that took a wrong step leaves the estimate metres
  // and tens of degrees off at a revisit, outside search_radius_m and max_correction_m. So a new
  // keyframe that no local candidate connected is also matched against submaps of old keyframes
  // within search_radius_m + drift_fraction x (path along the graph between the two), the drift
  // part capped at max_drift_reach_m, by the exact correlative search over a window that wide and
  // every yaw, then refined with D2D. A match enters only when it scores at least
  // global_min_score, beats the best pose more than ambiguity_exclusion_m away from it by
  // global_min_margin, and agrees with another loop (pairwise consistency, always on for these).
  bool global_search = true;
  double drift_fraction = 0.05;      // m of reach per m of path along the graph
  double max_drift_reach_m = 20.0;   // m, cap on the drift part of the reach
  int global_max_candidates = 1;     // submaps searched per new keyframe
  int global_search_every = 1;       // keyframes: searched on every n-th new keyframe only
  int submap_keyframes = 5;          // old keyframes on each side of the candidate in its submap
  double global_min_score = 0.6;     // mean raster value per point of the match
  // Over the best pose outside the match's neighbourhood: a pose at least ambiguity_exclusion_m
  // away or turned by at least ambiguity_exclusion_rad (correlative_candidates_2d's separation).
  double global_min_margin = 0.1;
  double ambiguity_exclusion_m = 1.5;    // m
  double ambiguity_exclusion_rad = 0.5;  // rad (~30 deg)
  // NDT levels of D2D's refinement of the match against the submap (otherwise as `registration`):
  // from within a cell and a yaw step of the right pose the coarse levels only lead it away
  // (intel 0.081 -> 0.076 m ATE with these, freiburg-079 0.080 m either way).
  std::vector<double> global_resolutions_m = {1.0, 0.5};
  // D2D may move the match by at most this much; farther, it slid off the match.
  double global_max_refinement_m = 0.5;
  double global_max_refinement_rad = 0.1;
  // The global search's loops keep scale 1 through the optimisation rounds of the update that adds
  // them (dynamic covariance scaling re-weights them from the next update on).
  bool global_full_weight_on_entry = true;
  double global_scan_voxel_m = 0.2;  // m, the new keyframe's cloud is voxel-filtered for the search
  CorrelativeOptions global_correlative = [] {
    CorrelativeOptions c;
    c.cell_m = 0.2;
    c.sigma_m = 0.2;
    c.yaw_step_rad = 0.035;  // 2 deg
    c.window_yaw_rad = M_PI;  // a wrong turn of the odometry can leave any heading
    c.guess_penalty = 0.0;    // the window is the drift the odometry may have: no pose in it is preferred
    c.free_space_penalty = 0.5;  // as the odometry's: a wall where the submap saw floor counts against
    return c;
  }();

  std::optional<OptionError> Validate() const;
};

struct KeyframeGraphOptions {
  LoopClosureOptions loop_closure;
  OptimizerOptions optimizer = [] {
    OptimizerOptions o;
    o.init = OptimizerOptions::Init::kAsGiven;  // incremental: start from the current estimates
    o.robust_loss = true;
    o.huber_delta = 1.0;
    o.refine_se_sync = false;  // the benchmark objective is not what a map needs; chi2 with Huber is
    o.max_iterations = 50;
    return o;
  }();
  bool planar = false;  // an SE(2) graph (2D lasers); otherwise SE(3)
  std::optional<OptionError> Validate() const;
};

// One loop-closure attempt, kept whether or not it was accepted (outcomes as data).
struct LoopClosureAttempt {
  std::uint64_t old_keyframe = 0;
  std::uint64_t new_keyframe = 0;
  Eigen::Isometry3d T_old_new = Eigen::Isometry3d::Identity();  // the registration's result
  bool accepted = false;
  bool converged = false;
  double overlap = 0.0;
  double correction_m = 0.0;
  double correction_rad = 0.0;
  double time_ms = 0.0;
  // The consistency check's cycle Mahalanobis distance to the best partner (0 when not checked,
  // infinity when no partner was found).
  double consistency_mahalanobis = 0.0;
  // The global search: its reach (= the window's half-width), the match's correlative score and the
  // best score more than ambiguity_exclusion_m away from the match (0 when not searched).
  bool global_search = false;
  double reach_m = 0.0;
  double match_score = 0.0;
  double runner_up_score = 0.0;
  std::string reason;  // why it was rejected, or "accepted"
};

// The global search's share of LoopClosureCounts.
struct GlobalSearchCounts {
  std::size_t candidates = 0;  // submaps searched
  std::size_t accepted = 0;
  std::size_t rejected_score = 0;
  std::size_t rejected_ambiguous = 0;
  std::size_t rejected_refinement = 0;  // D2D did not converge or slid off the match
  std::size_t rejected_overlap = 0;
  std::size_t rejected_inconsistent = 0;
  std::size_t pending = 0;
  std::size_t disabled_by_optimizer = 0;
};

// Loop-closure outcomes since the graph was made. accepted counts edges that entered the graph,
// disabled_by_optimizer those of them whose scale is below dcs_disabled_scale now.
struct LoopClosureCounts {
  std::size_t candidates = 0;  // registered
  std::size_t accepted = 0;
  std::size_t rejected_not_converged = 0;
  std::size_t rejected_correction = 0;
  std::size_t rejected_overlap = 0;
  std::size_t rejected_inconsistent = 0;  // no consistent partner within consistency_window
  std::size_t rejected_score = 0;         // global search: the match scored below global_min_score
  std::size_t rejected_ambiguous = 0;     // global search: another pose scored nearly as well
  std::size_t pending = 0;                // passed the registration checks, waiting for a partner
  std::size_t disabled_by_optimizer = 0;
  GlobalSearchCounts global;              // the global search's share of all of the above
  std::size_t rejected_by_check() const {
    return rejected_not_converged + rejected_correction + rejected_overlap + rejected_inconsistent + rejected_score +
           rejected_ambiguous;
  }
  // "accepted A (D disabled by the optimiser), rejected R: not converged N, correction C, overlap O,
  // score S, ambiguous M, inconsistent I; P pending; global search: G candidates, accepted A (D
  // disabled), rejected: score S, ambiguous M, refinement F, overlap O, inconsistent I; P pending"
  std::string summary() const;
};

struct KeyframeGraphUpdate {
  // Attempts decided in this update: the new keyframe's, and earlier ones a partner has now
  // accepted or whose window has now passed.
  std::vector<LoopClosureAttempt> attempts;
  bool optimized = false;
  int optimizer_rounds = 0;  // optimisations run (dynamic covariance scaling re-optimises)
  double optimize_ms = 0.0;
  std::string optimizer_message;
  LoopClosureCounts counts;  // after this update
};

class KeyframeGraph {
 public:
  struct Node {
    Keyframe keyframe;
    Eigen::Isometry3d T_map_sensor = Eigen::Isometry3d::Identity();  // current estimate
  };
  struct Edge {
    std::size_t from = 0, to = 0;  // node indices
    Eigen::Isometry3d T_from_to = Eigen::Isometry3d::Identity();
    Covariance6 covariance = Covariance6::Identity();  // as measured
    bool loop_closure = false;
    // Loop closures: dynamic covariance scaling s, the information used is s^2 times the measured
    // one (to_pose_graph too); chi2 under the measured information at the last optimum.
    double scale = 1.0;
    double chi2 = 0.0;
    bool global_search = false;  // a loop the global search found
  };

  // Throws std::invalid_argument naming the field when options.Validate() fails.
  explicit KeyframeGraph(const KeyframeGraphOptions& options);

  // Keyframes must come with increasing ids (the odometry's count from 0); a gap (a keyframe that
  // never arrived) is bridged by the odometry poses of the two around it, with the later one's
  // covariance. Throws std::invalid_argument for an id that does not increase.
  KeyframeGraphUpdate add(Keyframe keyframe);

  const std::vector<Node>& nodes() const { return nodes_; }
  const std::vector<Edge>& edges() const { return edges_; }
  std::size_t loop_closures() const;  // loop edges in the graph, disabled ones included
  const LoopClosureCounts& loop_closure_counts() const { return counts_; }
  // T_map_odom of the latest keyframe: maps odometry poses into the corrected map.
  Eigen::Isometry3d T_map_odom() const;
  // The graph in g2o form (vertex i = node i, vertex 0 fixed); information from the covariances,
  // loop edges' scaled by scale^2 (a disabled loop is written with its small information).
  PoseGraph to_pose_graph() const;
  // All keyframe clouds in the map frame at the current estimates, voxel-filtered (0: not filtered).
  PointCloud map_cloud(double voxel_m) const;

 private:
  struct Candidate {
    enum class Check { kPassed, kNotConverged, kCorrection, kOverlap, kScore, kAmbiguous };
    Check check = Check::kNotConverged;
    LoopClosureAttempt attempt;
    Edge edge;  // from = old node, to = new node
  };
  // Registers and applies the registration checks; the edge is set when they pass.
  Candidate register_candidate(std::size_t old_index, std::size_t new_index) const;
  // Global search: old keyframes within reach of the new one, their reach, best first.
  std::vector<std::pair<std::size_t, double>> global_candidates(std::size_t new_index) const;
  // Matches the new keyframe against the submap around the old one and applies the global checks.
  Candidate match_submap(std::size_t old_index, std::size_t new_index, double reach_m) const;
  // Shortest path (m) along odometry and enabled loop edges from node `from` to every node.
  std::vector<double> graph_path_m(std::size_t from) const;
  void count_rejection(const Candidate& candidate);
  // Mahalanobis distance of the cycle a * odometry * b^-1 * odometry (infinity if out of window).
  double cycle_mahalanobis(const Edge& a, const Edge& b) const;
  void accept(Candidate candidate, KeyframeGraphUpdate& update);
  // Loops from loop_edges_[first_new_loop] on entered in this update.
  bool optimize(KeyframeGraphUpdate& update, std::size_t first_new_loop);

  KeyframeGraphOptions options_;
  std::vector<Node> nodes_;
  std::vector<Edge> edges_;
  std::vector<std::size_t> odometry_edges_;  // [k]: the edge from node k to node k + 1
  std::vector<std::size_t> loop_edges_;      // accepted loop edges, in order of acceptance
  std::vector<Candidate> pending_;
  LoopClosureCounts counts_;
};

// Fraction of the source's voxels (voxel_m) that fall, after T_target_source, in a voxel the target
// occupies: the loop-closure overlap test, also used by inter-robot alignment (fleet_align).
double overlap_fraction(const PointCloud& source, const PointCloud& target, const Eigen::Isometry3d& T_target_source,
                        double voxel_m);

// A registration's covariance with floors added: sigma_translation_m^2 on the translation
// diagonal, sigma_rotation_rad^2 on the rotation's, symmetrised; a non-finite one counts as zero.
// D2D's Hessian covariance is over-confident (loop closures, inter-robot edges).
Covariance6 floored_covariance(Covariance6 covariance, double sigma_translation_m, double sigma_rotation_rad);

// Covariance (tangent, right perturbation) to the information matrix of a g2o edge of this kind:
// SE2 over (x, y, theta); SE3 over (x, y, z, qx, qy, qz), where the quaternion's vector part is half
// the rotation vector, so its block is 4x (2x across) the rotation-vector information.
Eigen::MatrixXd information_from_covariance(PoseGraph::Kind kind, const Covariance6& covariance);

}  // namespace semmap::pose_graph
