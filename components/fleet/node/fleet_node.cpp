// The fleet_map component, run under the robot id "fleet" (runtime::kFleetRobotId). In:
// semmap/keyframes (lossless), semmap/poses (map-like) and semmap/people of the robots its params
// take. Out, under its own robot id: semmap/keyframes (every robot's keyframes, fleet ids and
// stamps, pose in the fleet frame), semmap/poses (every placed keyframe in the fleet frame, after
// any robot's graph republished), semmap/map_cloud (merged, at most every map_period_s and on
// stop), semmap/people (in the fleet frame, one time-ordered stream: PeopleMerger) and, with republish_scans, each keyframe's cloud on
// semmap/scans (for places). The ordinary components then run on the fleet instance unchanged.
// A robot session without a known frame (no T_fleet_robotmap in the params, or a robot whose
// pipeline restarted) is aligned to the fleet map on a second thread (fleet_align::SessionAligner)
// every align.period_s while it grows; until then its keyframes are held back.
#include "fleet_node.hpp"

#include <semmap/msg/KeyframePubSubTypes.h>
#include <semmap/msg/PeoplePubSubTypes.h>
#include <semmap/msg/PointCloudPubSubTypes.h>
#include <semmap/msg/TrajectoryPubSubTypes.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <mutex>
#include <set>
#include <variant>

#include "semmap/core/format.hpp"
#include "semmap/core/pcd.hpp"
#include "semmap/core/tum.hpp"
#include "semmap/fleet_align/session_aligner.hpp"
#include "semmap/fleet/fleet_map.hpp"
#include "semmap/fleet/fleet_params.hpp"
#include "semmap/fleet/people_merger.hpp"
#include "semmap/runtime/convert.hpp"
#include "semmap/runtime/reader.hpp"
#include "semmap/runtime/work_queue.hpp"
#include "semmap/runtime/worker.hpp"
#include "semmap/runtime/writer.hpp"

namespace semmap::fleet {
namespace {

struct KeyframeIn {
  std::string robot_id;
  Keyframe keyframe;
};
struct PosesIn {
  std::string robot_id;
  Trajectory poses;
};
struct PeopleIn {
  std::string robot_id;
  msg::PeopleDetections message;
};

class FleetMapNode : public runtime::Component {
 public:
  void configure(const config::Node& params) override {
    options_ = read_fleet_map_options(params);
    for (const FleetRobotOptions& robot : options_.robots) listed_.insert(robot.robot_id);
    map_period_s_ = params.optional("map_period_s", map_period_s_);
    // A day at most: a larger period overflows the steady clock's duration (1e300 s did).
    params.check(require_in_range("map_period_s", map_period_s_, 0.0, 86400.0));
    people_options_.silence_s = params.optional("people_silence_s", people_options_.silence_s);
    people_options_.merge_radius_m = params.optional("people_merge_m", people_options_.merge_radius_m);
    if (auto e = people_options_.Validate()) {
      params.check(OptionError{e->field == "silence_s" ? "people_silence_s" : "people_merge_m", e->rule});
    }
    republish_scans_ = params.optional("republish_scans", republish_scans_);
    wait_for_keyframe_readers_ = params.optional("wait_for_keyframe_readers", wait_for_keyframe_readers_);
    params.check(require_non_negative("wait_for_keyframe_readers", wait_for_keyframe_readers_));
    if (params.has("out_dir")) out_dir_ = params.resolve_path(params.required<std::string>("out_dir"));
    if (auto align = params.optional_child("align")) read_align_options(*align);
  }

  void start(runtime::ComponentContext& context) override {
    context_ = &context;
    if (listed_.count(context.robot_id) > 0) {
      throw config::ConfigError("fleet_map runs under robot '" + context.robot_id +
                                "', which it also reads: run it under its own id (" + kFleetRobotId + ")");
    }
    fleet_ = std::make_unique<FleetMap>(options_);
    people_ = std::make_unique<PeopleMerger>(people_options_);
    update_progress();
    keyframe_writer_ = std::make_unique<runtime::Writer<msg::KeyframePubSubType>>(context.participant, runtime::topics::kKeyframes);
    poses_writer_ = std::make_unique<runtime::Writer<msg::TrajectoryPubSubType>>(context.participant, runtime::topics::kPoses);
    map_writer_ = std::make_unique<runtime::Writer<msg::PointCloudPubSubType>>(context.participant, runtime::topics::kMapCloud);
    people_writer_ =
        std::make_unique<runtime::Writer<msg::PeopleDetectionsPubSubType>>(context.participant, runtime::topics::kPeople);
    if (republish_scans_) {
      scan_writer_ = std::make_unique<runtime::Writer<msg::PointCloudPubSubType>>(context.participant, runtime::topics::kScans);
    }
    const auto on_error = [this](const std::string& why) { report_failure(why); };
    keyframe_reader_ = std::make_unique<runtime::Reader<msg::KeyframePubSubType>>(
        context, runtime::topics::kKeyframes,
        [this](const msg::Keyframe& m) {
          if (!wanted(m.robot_id())) return;
          events_.push(KeyframeIn{m.robot_id(), runtime::from_msg(m)});
          counters_.samples_in++;
        },
        std::nullopt, on_error);
    poses_reader_ = std::make_unique<runtime::Reader<msg::TrajectoryPubSubType>>(
        context, runtime::topics::kPoses,
        [this](const msg::Trajectory& m) {
          if (!wanted(m.robot_id())) return;
          events_.push(PosesIn{m.robot_id(), runtime::from_msg(m)});
          counters_.samples_in++;
        },
        std::nullopt, on_error);
    people_reader_ = std::make_unique<runtime::Reader<msg::PeopleDetectionsPubSubType>>(
        context, runtime::topics::kPeople,
        [this](const msg::PeopleDetections& m) {
          if (!wanted(m.robot_id())) return;
          events_.push(PeopleIn{m.robot_id(), m});
          counters_.samples_in++;
        },
        std::nullopt, on_error);
    std::string robots = options_.all_robots ? "every robot" : "";
    for (const FleetRobotOptions& robot : options_.robots) {
      robots += (robots.empty() ? "" : ", ") + robot.robot_id + (robot.T_fleet_robotmap ? "" : " (frame unknown)");
    }
    context.logger.info("merging " + robots + " into '" + context.robot_id + "', map voxel " +
                        format_number(options_.map_voxel_m) + " m" + (out_dir_.empty() ? "" : ", writing to " + out_dir_));
    worker_.start([this] { run(); });
    if (align_enabled_) align_worker_.start([this] { align_sessions(); });
  }

  void stop() override {
    align_stopping_ = true;  // a try under way ends at its next pair registration
    align_worker_.stop();
    keyframe_reader_.reset();
    poses_reader_.reset();
    people_reader_.reset();
    events_.close();  // the worker merges what is queued, publishes the final map, then ends
    worker_.stop();
    keyframe_writer_.reset();
    poses_writer_.reset();
    map_writer_.reset();
    people_writer_.reset();
    scan_writer_.reset();
  }

  std::string progress() const override {
    std::lock_guard<std::mutex> lock(progress_mutex_);
    return progress_;
  }

 private:
  using Event = std::variant<KeyframeIn, PosesIn, PeopleIn>;

  // Called on Fast DDS threads: only immutable state.
  bool wanted(const std::string& robot_id) const {
    if (robot_id == context_->robot_id || robot_id == kFleetRobotId) return false;
    return options_.all_robots || listed_.count(robot_id) > 0;
  }

  void run() {
    try {
      if (wait_for_keyframe_readers_ > 0) {
        const auto outcome = worker_.wait_until_ready(
            [this] { return keyframe_writer_->matched_readers() >= wait_for_keyframe_readers_; }, std::chrono::seconds(30));
        if (outcome == runtime::Worker::Wait::kTimedOut) {
          context_->logger.warn("fewer than " + std::to_string(wait_for_keyframe_readers_) +
                                " reader(s) of semmap/keyframes after 30 s; merging anyway");
        }
      }
      auto next_map = std::chrono::steady_clock::now();
      bool map_stale = false;
      while (auto event = events_.pop()) {
        std::lock_guard<std::mutex> lock(fleet_mutex_);
        bool poses_changed = false;
        if (auto* k = std::get_if<KeyframeIn>(&*event)) {
          const std::vector<Keyframe> released = fleet_->add_keyframe(k->robot_id, std::move(k->keyframe));
          for (const Keyframe& keyframe : released) publish_keyframe(keyframe);
          poses_changed = !released.empty();
          map_stale = map_stale || !released.empty();
        } else if (auto* p = std::get_if<PosesIn>(&*event)) {
          poses_changed = fleet_->set_poses(p->robot_id, p->poses);
          map_stale = map_stale || poses_changed;
        } else {
          add_people(std::get<PeopleIn>(*event));
          for (const PeopleScan& scan : people_->take_ready(wall_s())) publish_people(scan);
        }
        if (poses_changed) publish_poses();
        if (map_stale && std::chrono::steady_clock::now() >= next_map) {
          publish_map();
          map_stale = false;
          next_map = std::chrono::steady_clock::now() + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                                            std::chrono::duration<double>(map_period_s_));
        }
        update_progress();
      }
      std::lock_guard<std::mutex> lock(fleet_mutex_);
      if (map_stale) publish_map();
      for (const PeopleScan& scan : people_->flush()) publish_people(scan);
      update_progress();
      for (const FleetRobotStatus& s : fleet_->status()) {
        if (!s.seen) context_->logger.warn("robot '" + s.robot_id + "' never published anything the fleet map reads");
      }
      for (const FleetMap::SessionKey& key : fleet_->unaligned_sessions()) {
        const auto reason = last_alignment_.find(session_name(key));
        context_->logger.warn(std::to_string(fleet_->session_keyframes(key).size()) + " keyframe(s) of " +
                              session_name(key) + " were held back: its frame in the fleet frame never became known (" +
                              (reason == last_alignment_.end() ? std::string(align_enabled_ ? "no alignment tried"
                                                                                            : "align.enabled is false")
                                                               : "last alignment: " + reason->second) +
                              ")");
      }
      if (!out_dir_.empty() && fleet_->keyframes() > 0) write_outputs();
    } catch (const std::exception& e) {
      report_failure(std::string("fleet_map: ") + e.what());
    }
  }

  void read_align_options(const config::Node& align) {
    align_enabled_ = align.optional("enabled", align_enabled_);
    align_period_s_ = align.optional("period_s", align_period_s_);
    align.check(require_in_range("period_s", align_period_s_, 0.1, 3600.0));
    align_options_.max_registrations = align.optional("max_registrations", align_options_.max_registrations);
    align_options_.min_overlap = align.optional("min_overlap", align_options_.min_overlap);
    align_options_.min_consistent_matches = align.optional("min_consistent_matches", align_options_.min_consistent_matches);
    align_options_.max_ambiguity_ratio = align.optional("max_ambiguity_ratio", align_options_.max_ambiguity_ratio);
    align_options_.keyframe_stride = align.optional("keyframe_stride", align_options_.keyframe_stride);
    align.check(align_options_.Validate());
  }

  static std::string session_name(const FleetMap::SessionKey& key) {
    return "robot '" + key.robot_id + "'" + (key.session == 0 ? "" : " (session " + std::to_string(key.session + 1) + ")");
  }

  // The alignment thread: every period, of the sessions that grew (or whose fleet map grew by
  // kRetryAfterFleetKeyframes) since their last try, the one tried longest ago is aligned to the
  // fleet map as it is then, so no session that never aligns starves the others. The merge goes
  // on meanwhile: the fleet map is locked only to copy the keyframes out and to set the frame.
  // A try that throws is logged and counted as failed; the thread goes on.
  void align_sessions() {
    static constexpr std::size_t kRetryAfterFleetKeyframes = 10;
    struct Tried {
      std::size_t session_keyframes = 0, fleet_keyframes = 0;
      std::uint64_t turn = 0;  // when it was last tried (0: never)
    };
    fleet_align::SessionAligner aligner(align_options_);
    std::map<std::string, Tried> tried;  // by session name
    std::uint64_t turn = 0;
    const auto period = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
        std::chrono::duration<double>(align_period_s_));
    while (align_worker_.sleep_until(std::chrono::steady_clock::now() + period)) {
      std::optional<FleetMap::SessionKey> key;
      std::vector<Keyframe> reference, session;
      std::optional<Eigen::Isometry3d> prior;
      try {
        {
          std::lock_guard<std::mutex> lock(fleet_mutex_);
          const std::size_t fleet_keyframes = fleet_->keyframes();
          for (const FleetMap::SessionKey& candidate : fleet_->unaligned_sessions()) {
            const Tried& t = tried[session_name(candidate)];
            const std::size_t own = fleet_->session_keyframes_count(candidate);
            const bool grew = own > t.session_keyframes || fleet_keyframes >= t.fleet_keyframes + kRetryAfterFleetKeyframes;
            if (own == 0 || !grew) continue;
            if (!key || t.turn < tried[session_name(*key)].turn) key = candidate;
          }
          if (!key) continue;
          session = fleet_->session_keyframes(*key);
          reference = fleet_->fleet_keyframes();
          prior = fleet_->last_pose_before(*key);
          if (reference.empty() && !any_frame_configured()) {
            // No robot has a frame: the first unaligned session (config order) defines the fleet frame.
            context_->logger.info(session_name(*key) + " defines the fleet frame (no robot has a configured frame)");
            apply_frame(*key, Eigen::Isometry3d::Identity());
            continue;
          }
        }
        tried[session_name(*key)] = Tried{session.size(), reference.size(), ++turn};
        const fleet_align::AlignmentOutcome outcome =
            aligner.align(reference, session, prior, [this] { return align_stopping_.load(); });
        if (align_stopping_) return;
        {
          std::lock_guard<std::mutex> lock(fleet_mutex_);
          last_alignment_[session_name(*key)] = outcome.report.reason;
        }
        if (!outcome.alignment) {
          context_->logger.info(session_name(*key) + " not aligned yet (" + std::to_string(session.size()) +
                                " keyframes against the fleet's " + std::to_string(reference.size()) + "): " +
                                outcome.report.reason);
          continue;
        }
        const Eigen::Isometry3d& T = outcome.alignment->T_fleet_robot;
        context_->logger.info(session_name(*key) + " aligned to the fleet map: x " + format_number(T.translation().x()) +
                              " m, y " + format_number(T.translation().y()) + " m, yaw " +
                              format_number(fleet_align::yaw_of(T) * 180.0 / M_PI) + " deg (" + outcome.report.reason +
                              ", " + format_number(outcome.report.match_ms + outcome.report.optimize_ms) + " ms)");
        std::lock_guard<std::mutex> lock(fleet_mutex_);
        apply_frame(*key, T);
      } catch (const std::exception& e) {
        const std::string name = key ? session_name(*key) : std::string("a session");
        context_->logger.warn("alignment of " + name + " failed: " + e.what() + "; it stays held");
        std::lock_guard<std::mutex> lock(fleet_mutex_);
        if (key) last_alignment_[name] = std::string("failed: ") + e.what();
      }
    }
  }

  bool any_frame_configured() const {
    if (options_.default_T_fleet_robotmap) return true;
    for (const FleetRobotOptions& robot : options_.robots) {
      if (robot.T_fleet_robotmap) return true;
    }
    return false;
  }

  // Under fleet_mutex_.
  void apply_frame(const FleetMap::SessionKey& key, const Eigen::Isometry3d& T_fleet_sessionmap) {
    const std::vector<Keyframe> released = fleet_->set_session_frame(key.robot_id, key.session, T_fleet_sessionmap);
    for (const Keyframe& keyframe : released) publish_keyframe(keyframe);
    if (released.empty()) return;
    publish_poses();
    publish_map();
    update_progress();
  }

  void publish_keyframe(const Keyframe& keyframe) {
    runtime::to_msg(keyframe, context_->robot_id, keyframe_msg_);
    if (!keyframe_writer_->write(keyframe_msg_)) {
      context_->logger.warn("could not publish fleet keyframe " + std::to_string(keyframe.id) + " (readers did not keep up)");
    }
    counters_.samples_out++;
    if (scan_writer_) {
      runtime::to_msg(keyframe.cloud, context_->robot_id, scan_msg_);
      scan_writer_->write(scan_msg_);
    }
  }

  void publish_poses() {
    const Trajectory poses = fleet_->poses();
    if (poses.empty()) return;
    poses_writer_->write(runtime::to_msg(poses, context_->robot_id, "map", poses.back().stamp_ns));
    counters_.samples_out++;
  }

  void publish_map() {
    PointCloud map = fleet_->map_cloud();
    map.seq = ++map_version_;
    runtime::to_msg(map, context_->robot_id, map_msg_);
    map_writer_->write(map_msg_);
    counters_.samples_out++;
  }

  // Into the fleet frame, then into the merger: the fleet's flow tracker takes one scan per stamp, in order.
  void add_people(const PeopleIn& in) {
    std::vector<Eigen::Vector2d> positions;
    for (const auto& d : in.message.detections()) positions.emplace_back(d.x(), d.y());
    const auto in_fleet = fleet_->people_in_fleet(in.robot_id, positions);
    if (!in_fleet) return;
    std::vector<PersonDetection2D> detections;
    for (std::size_t i = 0; i < in_fleet->size(); ++i) {
      detections.push_back({(*in_fleet)[i], in.message.detections()[i].confidence()});
    }
    people_->add(in.robot_id, in.message.header().stamp_ns(), detections, wall_s());
  }

  void publish_people(const PeopleScan& scan) {
    msg::PeopleDetections out;
    out.robot_id(context_->robot_id);
    out.header().stamp_ns(scan.stamp_ns);
    out.header().frame_id("map");
    for (const PersonDetection2D& d : scan.detections) {
      msg::PersonDetection p;
      p.x(d.position_m.x());
      p.y(d.position_m.y());
      p.confidence(d.confidence);
      out.detections().push_back(p);
    }
    people_writer_->write(out);
    counters_.samples_out++;
  }

  static double wall_s() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
  }

  void update_progress() {
    std::string text;
    for (const FleetRobotStatus& s : fleet_->status()) {
      if (!text.empty()) text += "; ";
      text += s.robot_id + ": ";
      if (!s.seen) {
        text += "never seen";
        continue;
      }
      text += std::to_string(s.keyframes) + " keyframes, " + std::to_string(s.posed) + " placed";
      if (s.sessions > 1) text += ", " + std::to_string(s.sessions) + " sessions";
      if (s.held > 0) text += ", " + std::to_string(s.held) + " held (frame unknown)";
    }
    if (people_->dropped_late() > 0) text += "; " + std::to_string(people_->dropped_late()) + " people scans too late";
    std::lock_guard<std::mutex> lock(progress_mutex_);
    progress_ = text.empty() ? "no robot seen" : text;
  }

  void write_outputs() {
    std::filesystem::create_directories(out_dir_);
    write_tum(out_dir_ + "/poses.tum", fleet_->poses());
    write_pcd(out_dir_ + "/map.pcd", fleet_->map_cloud());
    context_->logger.info("wrote poses.tum and map.pcd (fleet frame) to " + out_dir_);
  }

  FleetMapOptions options_;
  bool align_enabled_ = true;
  double align_period_s_ = 3.0;
  fleet_align::FleetAlignOptions align_options_ = [] {
    fleet_align::FleetAlignOptions o;
    o.max_registrations = 150;  // one try stays within seconds (~4 yaws x 10-20 ms per pair)
    return o;
  }();
  std::set<std::string> listed_;
  double map_period_s_ = 5.0;
  bool republish_scans_ = true;
  int wait_for_keyframe_readers_ = 0;
  std::string out_dir_;
  runtime::ComponentContext* context_ = nullptr;
  std::unique_ptr<FleetMap> fleet_;
  PeopleMergeOptions people_options_;
  std::unique_ptr<PeopleMerger> people_;
  runtime::WorkQueue<Event> events_;  // unbounded: keyframes are lossless
  std::unique_ptr<runtime::Reader<msg::KeyframePubSubType>> keyframe_reader_;
  std::unique_ptr<runtime::Reader<msg::TrajectoryPubSubType>> poses_reader_;
  std::unique_ptr<runtime::Reader<msg::PeopleDetectionsPubSubType>> people_reader_;
  std::unique_ptr<runtime::Writer<msg::KeyframePubSubType>> keyframe_writer_;
  std::unique_ptr<runtime::Writer<msg::TrajectoryPubSubType>> poses_writer_;
  std::unique_ptr<runtime::Writer<msg::PointCloudPubSubType>> map_writer_;
  std::unique_ptr<runtime::Writer<msg::PeopleDetectionsPubSubType>> people_writer_;
  std::unique_ptr<runtime::Writer<msg::PointCloudPubSubType>> scan_writer_;
  msg::Keyframe keyframe_msg_;
  msg::PointCloud map_msg_;
  msg::PointCloud scan_msg_;
  // Guards fleet_, people_, the message buffers and the writers' use between the merge and the
  // alignment threads.
  std::mutex fleet_mutex_;
  std::map<std::string, std::string> last_alignment_;  // session name -> the last try's reason
  std::atomic<bool> align_stopping_{false};
  std::uint64_t map_version_ = 0;
  mutable std::mutex progress_mutex_;
  std::string progress_;
  // Last: destroyed first, so their threads never outlive what they use.
  runtime::Worker worker_;
  runtime::Worker align_worker_;
};

}  // namespace

void register_fleet_map_component(runtime::ComponentRegistry& registry) {
  registry.add("fleet_map", "merges robots' keyframes, pose graphs and people into the fleet frame (robot id 'fleet')",
               [] { return std::make_unique<FleetMapNode>(); });
}

}  // namespace semmap::fleet
