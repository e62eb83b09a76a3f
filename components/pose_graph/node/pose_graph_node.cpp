// The pose_graph component: the keyframe graph of one robot with loop closure. In: semmap/keyframes
// (lossless). Out: semmap/poses (optimised keyframe poses, T_map_sensor) after every keyframe and
// semmap/map_cloud (voxel-filtered map) at most every map_period_s and at the end, both map QoS
// (RELIABLE + TRANSIENT_LOCAL). With out_dir it also writes, on stop, what `semmap map` writes.
#include "pose_graph_node.hpp"

#include <semmap/msg/KeyframePubSubTypes.h>
#include <semmap/msg/PointCloudPubSubTypes.h>
#include <semmap/msg/TrajectoryPubSubTypes.h>

#include <atomic>
#include <chrono>
#include <filesystem>

#include "semmap/core/cloud_filters.hpp"
#include "semmap/core/format.hpp"
#include "semmap/core/g2o.hpp"
#include "semmap/core/map_keyframes.hpp"
#include "semmap/core/pcd.hpp"
#include "semmap/core/tum.hpp"
#include "semmap/pose_graph/keyframe_graph.hpp"
#include "semmap/pose_graph/keyframe_graph_params.hpp"
#include "semmap/runtime/convert.hpp"
#include "semmap/runtime/reader.hpp"
#include "semmap/runtime/work_queue.hpp"
#include "semmap/runtime/worker.hpp"
#include "semmap/runtime/writer.hpp"

namespace semmap::pose_graph {
namespace {

class PoseGraphNode : public runtime::Component {
 public:
  void configure(const config::Node& params) override {
    read_keyframe_graph_options(params, options_);
    map_voxel_m_ = params.optional("map_voxel_m", map_voxel_m_);
    params.check(require_non_negative("map_voxel_m", map_voxel_m_));
    map_period_s_ = params.optional("map_period_s", map_period_s_);
    // A day at most: a larger period overflows the steady clock's duration (1e300 s did).
    params.check(require_in_range("map_period_s", map_period_s_, 0.0, 86400.0));
    if (params.has("out_dir")) out_dir_ = params.resolve_path(params.required<std::string>("out_dir"));
  }

  void start(runtime::ComponentContext& context) override {
    context_ = &context;
    graph_ = std::make_unique<KeyframeGraph>(options_);
    poses_writer_ = std::make_unique<runtime::Writer<msg::TrajectoryPubSubType>>(context.participant, runtime::topics::kPoses);
    map_writer_ = std::make_unique<runtime::Writer<msg::PointCloudPubSubType>>(context.participant, runtime::topics::kMapCloud);
    keyframe_reader_ = std::make_unique<runtime::Reader<msg::KeyframePubSubType>>(
        context, runtime::topics::kKeyframes,
        [this](const msg::Keyframe& m) {
          keyframes_.push(runtime::from_msg(m));
          counters_.samples_in++;
        },
        context.robot_id, [this](const std::string& why) { report_failure(why); });
    context.logger.info(std::string("pose graph: loop closure ") + (options_.loop_closure.enabled ? "on" : "off") +
                        ", search radius " + format_number(options_.loop_closure.search_radius_m) + " m, map voxel " +
                        format_number(map_voxel_m_) + " m" + (out_dir_.empty() ? "" : ", writing to " + out_dir_));
    worker_.start([this] { run(); });
  }

  void stop() override {
    keyframe_reader_.reset();
    keyframes_.close();  // the worker adds what is queued, publishes the final map, then ends
    worker_.stop();
    if (!out_dir_.empty() && graph_ && !graph_->nodes().empty()) write_outputs();
    poses_writer_.reset();
    map_writer_.reset();
  }

  std::string progress() const override {
    return std::to_string(added_) + " keyframes, " + std::to_string(loops_) + " loop closures";
  }

 private:
  void run() {
    auto next_map = std::chrono::steady_clock::now();
    bool map_stale = false;
    while (auto keyframe = keyframes_.pop()) {
      const std::uint64_t expected = graph_->nodes().empty() ? 0 : graph_->nodes().back().keyframe.id + 1;
      if (!graph_->nodes().empty() && keyframe->id < expected) {
        report_failure("keyframe " + std::to_string(keyframe->id) + " arrived after keyframe " +
                       std::to_string(expected - 1) + " (the odometry restarted; restart the pose graph with it)");
        return;
      }
      if (keyframe->id != expected) {
        context_->logger.warn("keyframes " + std::to_string(expected) + " to " + std::to_string(keyframe->id - 1) +
                              " never arrived; bridging the gap with the odometry poses");
      }
      const KeyframeGraphUpdate update = graph_->add(std::move(*keyframe));
      ++added_;
      for (const auto& attempt : update.attempts) {
        if (attempt.accepted) {
          ++loops_;
          context_->logger.info("loop closure " + std::to_string(attempt.old_keyframe) + " <- " +
                                std::to_string(attempt.new_keyframe) + " (overlap " + format_number(attempt.overlap) +
                                ", correction " + format_number(attempt.correction_m) + " m)");
        }
      }
      publish_poses();
      map_stale = true;
      if (std::chrono::steady_clock::now() >= next_map) {
        publish_map();
        map_stale = false;
        next_map = std::chrono::steady_clock::now() + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                                          std::chrono::duration<double>(map_period_s_));
      }
    }
    if (map_stale) publish_map();
  }

  Trajectory keyframe_poses() const {
    Trajectory poses;
    for (const auto& node : graph_->nodes()) poses.push_back({node.keyframe.stamp_ns, node.T_map_sensor});
    return poses;
  }

  void publish_poses() {
    const Trajectory poses = keyframe_poses();
    poses_writer_->write(runtime::to_msg(poses, context_->robot_id, "map", poses.back().stamp_ns));
    counters_.samples_out++;
  }

  void publish_map() {
    PointCloud map = graph_->map_cloud(map_voxel_m_);
    map.stamp_ns = graph_->nodes().back().keyframe.stamp_ns;
    map.seq = added_;
    runtime::to_msg(map, context_->robot_id, map_msg_);
    map_writer_->write(map_msg_);
    counters_.samples_out++;
  }

  void write_outputs() {
    std::filesystem::create_directories(out_dir_);
    MapKeyframes keyframes{keyframe_poses(), {}};
    for (const auto& node : graph_->nodes()) keyframes.clouds.push_back(node.keyframe.cloud);
    write_map_keyframes(out_dir_, keyframes);
    write_g2o(out_dir_ + "/graph.g2o", graph_->to_pose_graph());
    write_pcd(out_dir_ + "/map.pcd", graph_->map_cloud(map_voxel_m_));
    context_->logger.info("wrote keyframes.tum, keyframes/, graph.g2o and map.pcd to " + out_dir_);
  }

  KeyframeGraphOptions options_;
  double map_voxel_m_ = 0.1;
  double map_period_s_ = 5.0;
  std::string out_dir_;
  runtime::ComponentContext* context_ = nullptr;
  std::unique_ptr<KeyframeGraph> graph_;
  runtime::WorkQueue<Keyframe> keyframes_;  // unbounded: keyframes are lossless
  std::unique_ptr<runtime::Reader<msg::KeyframePubSubType>> keyframe_reader_;
  std::unique_ptr<runtime::Writer<msg::TrajectoryPubSubType>> poses_writer_;
  std::unique_ptr<runtime::Writer<msg::PointCloudPubSubType>> map_writer_;
  msg::PointCloud map_msg_;
  runtime::Worker worker_;
  std::atomic<std::uint64_t> added_{0};
  std::atomic<std::uint64_t> loops_{0};
};

}  // namespace

void register_pose_graph_component(runtime::ComponentRegistry& registry) {
  registry.add("pose_graph", "keyframe pose graph with D2D loop closure; optimised poses and the 3D map",
               [] { return std::make_unique<PoseGraphNode>(); });
}

}  // namespace semmap::pose_graph
