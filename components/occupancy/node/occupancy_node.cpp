// The occupancy component. In: semmap/keyframes (clouds, lossless) and semmap/poses (the pose
// graph's optimised keyframe poses, map-like). A keyframe is raytraced once the pose graph has
// placed it; when a loop closure moves keyframes the map is rebuilt (OccupancyMapper). Out:
// semmap/occupancy (map-like), republished when it changes; on stop, out_dir/occupancy.yaml +
// .pgm + .png when out_dir is given.
#include "occupancy_node.hpp"

#include <semmap/msg/KeyframePubSubTypes.h>
#include <semmap/msg/OccupancyGridPubSubTypes.h>
#include <semmap/msg/TrajectoryPubSubTypes.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <map>
#include <variant>

#include "semmap/core/format.hpp"
#include "semmap/core/map_server.hpp"
#include "semmap/occupancy/keyframe_pairing.hpp"
#include "semmap/occupancy/occupancy_mapper.hpp"
#include "semmap/occupancy/occupancy_params.hpp"
#include "semmap/occupancy/occupancy_render.hpp"
#include "semmap/runtime/convert.hpp"
#include "semmap/runtime/reader.hpp"
#include "semmap/runtime/work_queue.hpp"
#include "semmap/runtime/worker.hpp"
#include "semmap/runtime/writer.hpp"

namespace semmap::occupancy {
namespace {

class OccupancyNode : public runtime::Component {
 public:
  void configure(const config::Node& params) override {
    read_occupancy_options(params, options_);
    // Live, one keyframe far away (a bad pose, a foreign robot's) must not end the map.
    options_.drop_keyframes_over_limit = true;
    publish_period_s_ = params.optional("publish_period_s", publish_period_s_);
    // A day at most: a larger period overflows the steady clock's duration (1e300 s did).
    params.check(require_in_range("publish_period_s", publish_period_s_, 0.0, 86400.0));
    if (params.has("out_dir")) out_dir_ = params.resolve_path(params.required<std::string>("out_dir"));
  }

  void start(runtime::ComponentContext& context) override {
    context_ = &context;
    mapper_ = std::make_unique<OccupancyMapper>(options_);
    grid_writer_ = std::make_unique<runtime::Writer<msg::OccupancyGridPubSubType>>(context.participant,
                                                                                   runtime::topics::kOccupancy);
    const auto on_error = [this](const std::string& why) { report_failure(why); };
    keyframe_reader_ = std::make_unique<runtime::Reader<msg::KeyframePubSubType>>(
        context, runtime::topics::kKeyframes,
        [this](const msg::Keyframe& m) {
          events_.push(runtime::from_msg(m));
          counters_.samples_in++;
        },
        context.robot_id, on_error);
    poses_reader_ = std::make_unique<runtime::Reader<msg::TrajectoryPubSubType>>(
        context, runtime::topics::kPoses,
        [this](const msg::Trajectory& m) {
          events_.push(runtime::from_msg(m));
          counters_.samples_in++;
        },
        context.robot_id, on_error);
    context.logger.info(format_number(options_.resolution_m) + " m voxels, band " +
                        format_number(options_.band.h_min_m) + " to " + format_number(options_.band.h_max_m) +
                        " m above the floor" + (out_dir_.empty() ? "" : ", writing to " + out_dir_));
    worker_.start([this] { run(); });
  }

  void stop() override {
    keyframe_reader_.reset();
    poses_reader_.reset();
    events_.close();  // the worker drains what is queued, publishes the last grid, then ends
    worker_.stop();
    grid_writer_.reset();
  }

  std::string progress() const override {
    return std::to_string(keyframes_mapped_) + " keyframes mapped, " + std::to_string(rebuilds_) + " rebuilds, grid v" +
           std::to_string(version_);
  }

 private:
  using Event = std::variant<Keyframe, Trajectory>;

  void run() {
    auto next_publish = std::chrono::steady_clock::now();
    bool unpublished = false;
    try {
      while (auto event = events_.pop()) {
        if (auto* keyframe = std::get_if<Keyframe>(&*event)) {
          waiting_.add(keyframe->stamp_ns, std::move(keyframe->cloud));
        } else {
          poses_ = std::get<Trajectory>(std::move(*event));
        }
        place_waiting_keyframes();
        if (mapper_->keyframes() == 0) continue;
        const OccupancyUpdate update = mapper_->update();
        for (const RejectedKeyframe& r : update.rejected) {
          context_->drops->record(runtime::topics::kKeyframes.name, "a keyframe beyond the map's cell limit",
                                  "keyframe " + std::to_string(r.stamp_ns) + " ns not mapped: " + r.reason);
        }
        if (update.keyframes_inserted == 0) continue;
        keyframes_mapped_ = mapper_->keyframes();
        if (update.rebuilt) {
          ++rebuilds_;
          context_->logger.info("rebuilt from " + std::to_string(update.keyframes_inserted) +
                                " keyframes (" + update.reason + ") in " + format_number(update.time_ms) + " ms");
        }
        unpublished = true;
        if (std::chrono::steady_clock::now() >= next_publish) {
          publish();
          unpublished = false;
          next_publish = std::chrono::steady_clock::now() +
                         std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                             std::chrono::duration<double>(publish_period_s_));
        }
      }
      if (unpublished) publish();
      if (!waiting_.empty()) {
        context_->logger.warn(std::to_string(waiting_.size()) + " keyframe(s) never got a pose from the pose graph");
      }
      if (!out_dir_.empty() && mapper_->voxels()) write_outputs();
    } catch (const MapTooLarge& e) {
      report_failure(e.what());
    } catch (const std::exception& e) {
      report_failure(std::string("occupancy: ") + e.what());
    }
  }

  // Keyframes are raytraced at the pose graph's pose, so they wait for it.
  void place_waiting_keyframes() {
    waiting_.place(poses_, *mapper_);
    mapper_->set_poses(poses_);
  }

  void publish() {
    const OccupancyGrid grid = cropped_to_known(mapper_->grid());
    const Trajectory poses = mapper_->keyframe_poses();
    runtime::to_msg(grid, context_->robot_id, poses.back().stamp_ns, grid_msg_);
    grid_msg_.version(++version_);
    grid_msg_.h_min_m(options_.band.h_min_m);
    grid_msg_.h_max_m(options_.band.h_max_m);
    grid_msg_.keyframes(static_cast<std::uint32_t>(poses.size()));
    grid_writer_->write(grid_msg_);
    counters_.samples_out++;
  }

  void write_outputs() {
    std::filesystem::create_directories(out_dir_);
    const OccupancyGrid grid = cropped_to_known(mapper_->grid());
    write_map_server(out_dir_ + "/occupancy.yaml", grid);
    write_occupancy_png(out_dir_ + "/occupancy.png", grid, mapper_->keyframe_poses());
    context_->logger.info("wrote occupancy.yaml, occupancy.pgm and occupancy.png to " + out_dir_);
  }

  OccupancyOptions options_;
  double publish_period_s_ = 1.0;
  std::string out_dir_;
  runtime::ComponentContext* context_ = nullptr;
  std::unique_ptr<OccupancyMapper> mapper_;
  runtime::WorkQueue<Event> events_;  // unbounded: keyframes are lossless
  WaitingKeyframes waiting_;  // keyframe clouds until their pose arrives
  Trajectory poses_;
  std::unique_ptr<runtime::Reader<msg::KeyframePubSubType>> keyframe_reader_;
  std::unique_ptr<runtime::Reader<msg::TrajectoryPubSubType>> poses_reader_;
  std::unique_ptr<runtime::Writer<msg::OccupancyGridPubSubType>> grid_writer_;
  msg::OccupancyGrid grid_msg_;
  runtime::Worker worker_;
  std::atomic<std::uint64_t> keyframes_mapped_{0};
  std::atomic<std::uint64_t> rebuilds_{0};
  std::atomic<std::uint64_t> version_{0};
};

}  // namespace

void register_occupancy_component(runtime::ComponentRegistry& registry) {
  registry.add("occupancy", "raytraced 3D occupancy and the 2D navigation map, rebuilt after loop closures",
               [] { return std::make_unique<OccupancyNode>(); });
}

}  // namespace semmap::occupancy
