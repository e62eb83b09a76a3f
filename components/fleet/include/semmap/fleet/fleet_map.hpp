#pragma once
// The fleet map: the keyframes and pose graphs of several robots in one frame. Each robot's
// keyframes get fleet-unique ids (FleetIdScheme) and fleet-unique stamps (the robot's stamp, moved
// on by 1 ns while another robot's keyframe holds it: the consumers of the fleet instance, such as
// occupancy, match keyframes and poses by stamp, and simulated robots share a clock). A robot's
// pose graph republishing moves its keyframes; the fleet poses are every robot's latest graph
// poses mapped by its T_fleet_robotmap. A robot whose frame is not known yet has its keyframes
// held back; setting its frame (an alignment, at run time) releases them.
//
// Sessions: a robot whose pipeline restarts (a killed process, a reboot) starts a new odometry
// frame and counts keyframe ids from 0 again. A keyframe with a new stamp and an id not above the
// robot's last one opens a new session: its own map frame, unknown until an alignment sets it
// (set_session_frame), and its own block of fleet ids after the previous session's (with a gap
// of kSessionIdGap for late keyframes). A keyframe stamped before the current session began is a
// late one of an earlier session and joins that. What the
// earlier sessions merged stays in the fleet map at its last graph poses.

#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "semmap/core/keyframe.hpp"
#include "semmap/core/point_cloud.hpp"
#include "semmap/core/pose.hpp"
#include "semmap/fleet/fleet_ids.hpp"
#include "semmap/fleet/fleet_options.hpp"
#include "semmap/fleet/frame_table.hpp"

namespace semmap::fleet {

// A robot's state as the status heartbeat reports it.
struct FleetRobotStatus {
  std::string robot_id;
  bool listed = false;
  bool seen = false;          // any sample of it arrived
  bool frame_known = false;   // of its current session
  std::size_t sessions = 0;   // pipeline runs seen (1 + restarts)
  std::size_t keyframes = 0;  // in the fleet map
  std::size_t held = 0;       // waiting for the robot's frame
  std::size_t posed = 0;      // with a pose from the robot's pose graph
  std::size_t people_dropped = 0;  // detections that came while its frame was unknown
};

class FleetMap {
 public:
  // Throws std::invalid_argument when options.Validate() fails.
  explicit FleetMap(const FleetMapOptions& options);

  bool accepts(const std::string& robot_id) const { return frames_.accepts(robot_id); }

  // A robot's keyframe (its own id, stamp, T_odom_sensor). Returns the fleet keyframes now in the
  // fleet frame: this one, or none while the robot's frame is unknown. A keyframe of a robot the
  // fleet does not take is ignored. Throws std::out_of_range when its id does not fit the scheme.
  std::vector<Keyframe> add_keyframe(const std::string& robot_id, Keyframe keyframe);
  // A robot's pose graph republished (T_robotmap_sensor by the robot's stamps). Returns whether
  // the fleet poses changed.
  bool set_poses(const std::string& robot_id, const Trajectory& poses_robotmap);
  // The robot's frame (of its first session) became known or changed (alignment). Returns the
  // keyframes released. Throws std::invalid_argument as FrameTable::set_frame.
  std::vector<Keyframe> set_frame(const std::string& robot_id, const Eigen::Isometry3d& T_fleet_robotmap);
  // The same for one session (0 is the first: set_frame). Throws std::invalid_argument for an
  // unknown robot or session or a transform that is not finite.
  std::vector<Keyframe> set_session_frame(const std::string& robot_id, std::size_t session,
                                          const Eigen::Isometry3d& T_fleet_sessionmap);

  // The sessions whose frame is not known, oldest first, and one session's keyframes in its own
  // map frame (T_odom_sensor = the graph pose, else the odometry pose), by stamp; fleet ids.
  struct SessionKey {
    std::string robot_id;
    std::size_t session = 0;
  };
  std::vector<SessionKey> unaligned_sessions() const;
  std::vector<Keyframe> session_keyframes(const SessionKey& key) const;
  std::size_t session_keyframes_count(const SessionKey& key) const;
  // Where a later session is expected to start: the fleet pose (T_fleet_sensor) of the robot's
  // latest keyframe in an earlier session whose frame is known. A restarted pipeline's map frame
  // is the sensor pose of its first keyframe, so this is a prior for its T_fleet_sessionmap.
  std::optional<Eigen::Isometry3d> last_pose_before(const SessionKey& key) const;
  // Every keyframe in the fleet frame (graph pose, else odometry), by fleet stamp.
  std::vector<Keyframe> fleet_keyframes() const;

  // People detections (x, y on the floor) of a robot in the fleet frame; nullopt when the fleet
  // does not take the robot or its frame is not known yet (then they are counted as dropped).
  std::optional<std::vector<Eigen::Vector2d>> people_in_fleet(const std::string& robot_id,
                                                              const std::vector<Eigen::Vector2d>& detections);

  // Every keyframe in the fleet frame with a pose from its robot's graph: (fleet stamp,
  // T_fleet_sensor), by stamp.
  Trajectory poses() const;
  // The keyframes' clouds at their fleet poses (graph pose, else odometry), frame "map" (the fleet
  // frame), voxel-filtered at map_voxel_m.
  PointCloud map_cloud() const;
  std::size_t keyframes() const;  // in the fleet frame
  std::vector<FleetRobotStatus> status() const;
  const FleetIdScheme& ids() const { return ids_; }

 private:
  struct Held {
    Keyframe keyframe;  // the robot's cloud and odometry pose; id and stamp the fleet's
    std::optional<Eigen::Isometry3d> T_robotmap_sensor;  // from the robot's pose graph
    std::size_t session = 0;
  };
  struct Session {
    std::optional<Eigen::Isometry3d> T_fleet_sessionmap;  // session 0: the frame table's
    std::uint64_t id_offset = 0;   // added to the robot's keyframe ids
    std::uint64_t max_keyframe_id = 0;
    std::int64_t first_stamp_ns = 0;  // the robot's stamp of its first keyframe
  };
  // Fleet ids kept free after a session's highest when the next one opens (late keyframes).
  static constexpr std::uint64_t kSessionIdGap = 1000;
  struct RobotState {
    std::map<std::int64_t, Held> by_robot_stamp;
    // The graph's, by the robot's stamp; stamps grow across sessions, so one map serves them all.
    std::map<std::int64_t, Eigen::Isometry3d> latest_poses;
    std::vector<Session> sessions;
    bool seen = false;
    std::size_t people_dropped = 0;
  };

  std::optional<Eigen::Isometry3d> frame_of(const RobotEntry& robot, const RobotState& state, std::size_t session) const;
  Keyframe in_fleet_frame(const Eigen::Isometry3d& T_fleet_sessionmap, const Held& held) const;
  std::vector<Keyframe> released(const RobotEntry& robot, const RobotState& state, std::size_t session) const;
  std::int64_t unique_stamp(std::int64_t robot_stamp_ns);

  FleetMapOptions options_;
  FrameTable frames_;
  FleetIdScheme ids_;
  std::map<std::string, RobotState> robots_;
  std::set<std::int64_t> stamps_in_use_;
};

}  // namespace semmap::fleet
