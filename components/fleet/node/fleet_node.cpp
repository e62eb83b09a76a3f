// The fleet_map component, run under the robot id "fleet" (runtime::kFleetRobotId). In:
// semmap/keyframes (lossless), semmap/poses (map-like) and semmap/people of the robots its params
// take. Out, under its own robot id: semmap/keyframes (every robot's keyframes, fleet ids and
// stamps, pose in the fleet frame), semmap/poses (every placed keyframe in the fleet frame, after
// any robot's graph republished), semmap/map_cloud (merged, at most every map_period_s and on
// stop), semmap/people (in the fleet frame, one time-ordered stream: PeopleMerger) and, with republish_scans, each keyframe's cloud on
// semmap/scans (for places). The ordinary components then run on the fleet instance unchanged.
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
    params.check(require_non_negative("map_period_s", map_period_s_));
    people_options_.silence_s = params.optional("people_silence_s", people_options_.silence_s);
    people_options_.merge_radius_m = params.optional("people_merge_m", people_options_.merge_radius_m);
    if (auto e = people_options_.Validate()) {
      params.check(OptionError{e->field == "silence_s" ? "people_silence_s" : "people_merge_m", e->rule});
    }
    republish_scans_ = params.optional("republish_scans", republish_scans_);
    wait_for_keyframe_readers_ = params.optional("wait_for_keyframe_readers", wait_for_keyframe_readers_);
    params.check(require_non_negative("wait_for_keyframe_readers", wait_for_keyframe_readers_));
    if (params.has("out_dir")) out_dir_ = params.resolve_path(params.required<std::string>("out_dir"));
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
        context.participant, runtime::topics::kKeyframes,
        [this](const msg::Keyframe& m) {
          if (!wanted(m.robot_id())) return;
          events_.push(KeyframeIn{m.robot_id(), runtime::from_msg(m)});
          counters_.samples_in++;
        },
        std::nullopt, on_error);
    poses_reader_ = std::make_unique<runtime::Reader<msg::TrajectoryPubSubType>>(
        context.participant, runtime::topics::kPoses,
        [this](const msg::Trajectory& m) {
          if (!wanted(m.robot_id())) return;
          events_.push(PosesIn{m.robot_id(), runtime::from_msg(m)});
          counters_.samples_in++;
        },
        std::nullopt, on_error);
    people_reader_ = std::make_unique<runtime::Reader<msg::PeopleDetectionsPubSubType>>(
        context.participant, runtime::topics::kPeople,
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
  }

  void stop() override {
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
      if (map_stale) publish_map();
      for (const PeopleScan& scan : people_->flush()) publish_people(scan);
      update_progress();
      for (const FleetRobotStatus& s : fleet_->status()) {
        if (!s.seen) context_->logger.warn("robot '" + s.robot_id + "' never published anything the fleet map reads");
        if (s.held > 0) context_->logger.warn(std::to_string(s.held) + " keyframe(s) of robot '" + s.robot_id +
                                              "' were held back: its frame in the fleet frame never became known");
      }
      if (!out_dir_.empty() && fleet_->keyframes() > 0) write_outputs();
    } catch (const std::exception& e) {
      report_failure(std::string("fleet_map: ") + e.what());
    }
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
      text += s.frame_known ? std::to_string(s.keyframes) + " keyframes, " + std::to_string(s.posed) + " placed"
                            : "frame unknown, " + std::to_string(s.held) + " keyframes held";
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
  runtime::Worker worker_;
  std::uint64_t map_version_ = 0;
  mutable std::mutex progress_mutex_;
  std::string progress_;
};

}  // namespace

void register_fleet_map_component(runtime::ComponentRegistry& registry) {
  registry.add("fleet_map", "merges robots' keyframes, pose graphs and people into the fleet frame (robot id 'fleet')",
               [] { return std::make_unique<FleetMapNode>(); });
}

}  // namespace semmap::fleet
