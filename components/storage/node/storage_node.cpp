// The storage component. In: semmap/decluttered (the declutter component's map), and when they are
// published semmap/flow (the CLiFF-map), semmap/pick_slots and semmap/poses (the keyframe poses:
// the paths the robots drove, kept free of storage). Runs find_storage on the newest of
// each, at most every period_s, once a decluttered map has arrived. Out: semmap/storage
// (StorageRegions, map-like), published when the suggestion changes; on stop, out_dir/storage.json,
// .geojson, storage_mask.yaml + .pgm and storage.png when out_dir is given.
#include "storage_node.hpp"

#include <semmap/msg/DeclutteredGridPubSubTypes.h>
#include <semmap/msg/FlowMapPubSubTypes.h>
#include <semmap/msg/PickSlotsPubSubTypes.h>
#include <semmap/msg/StorageRegionsPubSubTypes.h>
#include <semmap/msg/TrajectoryPubSubTypes.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <optional>

#include "declutter_convert.hpp"
#include "flow_convert.hpp"
#include "storage_convert.hpp"
#include "semmap/core/format.hpp"
#include "semmap/runtime/convert.hpp"
#include "semmap/runtime/reader.hpp"
#include "semmap/runtime/topics.hpp"
#include "semmap/runtime/worker.hpp"
#include "semmap/runtime/writer.hpp"
#include "semmap/storage/storage_output.hpp"
#include "semmap/storage/robot_paths.hpp"
#include "semmap/storage/storage_params.hpp"
#include "semmap/storage/storage_render.hpp"

namespace semmap::storage {
namespace {

class StorageNode : public runtime::Component {
 public:
  void configure(const config::Node& params) override {
    read_storage_options(params, options_);
    period_s_ = params.optional("period_s", period_s_);
    // A day at most: a larger period overflows the steady clock's duration (1e300 s did).
    params.check(require_in_range("period_s", period_s_, 0.0, 86400.0));
    use_pick_slots_ = params.optional("use_pick_slots", use_pick_slots_);
    use_poses_ = params.optional("use_poses", use_poses_);
    if (params.has("out_dir")) out_dir_ = params.resolve_path(params.required<std::string>("out_dir"));
  }

  void start(runtime::ComponentContext& context) override {
    context_ = &context;
    auto failed = [this](const std::string& why) { report_failure(why); };
    storage_writer_ =
        std::make_unique<runtime::Writer<msg::StorageRegionsPubSubType>>(context.participant, runtime::topics::kStorage);
    map_reader_ = std::make_unique<runtime::Reader<msg::DeclutteredGridPubSubType>>(
        context, runtime::topics::kDecluttered,
        [this](const msg::DeclutteredGrid& m) {
          OccupancyGrid grid = declutter::from_msg(m).decluttered;
          update([&] { inputs_.map = std::move(grid); inputs_.stamp_ns = m.header().stamp_ns(); });
        },
        context.robot_id, failed);
    flow_reader_ = std::make_unique<runtime::Reader<msg::FlowMapPubSubType>>(
        context, runtime::topics::kFlow,
        [this](const msg::FlowMap& m) {
          FlowInput flow = flow_input(flow::from_msg(m));
          update([&] { inputs_.flow = std::move(flow); });
        },
        context.robot_id, failed);
    if (use_pick_slots_) {
      slots_reader_ = std::make_unique<runtime::Reader<msg::PickSlotsPubSubType>>(
          context, runtime::topics::kPickSlots,
          [this](const msg::PickSlots& m) {
            std::vector<PickSlot> slots = runtime::from_msg(m);
            update([&] { inputs_.slots = std::move(slots); });
          },
          context.robot_id, failed);
    }
    if (use_poses_) {
      poses_reader_ = std::make_unique<runtime::Reader<msg::TrajectoryPubSubType>>(
          context, runtime::topics::kPoses,
          [this](const msg::Trajectory& m) {
            std::vector<Eigen::Vector2d> positions;
            positions.reserve(m.poses().size());
            for (const PoseStamped& pose : runtime::from_msg(m)) positions.push_back(pose.T_frame_body.translation().head<2>());
            std::vector<RobotPath> paths = robot_paths(positions);
            update([&] { inputs_.paths = std::move(paths); });
          },
          context.robot_id, failed);
    }
    context.logger.info("clearance " + format_number(options_.clearance_m) + " m, busy " +
                        format_number(100 * options_.busy_share) + " %, at most every " + format_number(period_s_) +
                        " s" + (out_dir_.empty() ? "" : ", writing to " + out_dir_));
    worker_.start([this] { run(); });
  }

  void stop() override {
    map_reader_.reset();
    flow_reader_.reset();
    slots_reader_.reset();
    poses_reader_.reset();
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stopping_ = true;  // the worker runs on inputs still waiting, publishes, writes, then ends
    }
    changed_.notify_all();
    worker_.stop();
    storage_writer_.reset();
  }

  std::string progress() const override {
    return std::to_string(runs_) + " runs, " + std::to_string(regions_) + " regions, v" + std::to_string(version_);
  }

 private:
  struct Inputs {
    std::optional<OccupancyGrid> map;
    std::int64_t stamp_ns = 0;
    std::optional<FlowInput> flow;
    std::vector<PickSlot> slots;
    std::vector<RobotPath> paths;  // map frame, one per robot
  };

  template <class Change>
  void update(Change&& change) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      change();
      dirty_ = true;
    }
    changed_.notify_one();
    counters_.samples_in++;
  }

  void run() {
    try {
      auto next_run = std::chrono::steady_clock::now();
      while (std::optional<Inputs> inputs = next_inputs(next_run)) {
        try {
          suggest(*inputs);
        } catch (const std::exception& e) {
          // Inputs the finder cannot take are skipped, not fatal: the next inputs run as usual.
          context_->drops->record(runtime::topics::kDecluttered.name, "inputs storage could not process",
                                  std::string("no suggestion from these inputs: ") + e.what());
        }
        next_run = std::chrono::steady_clock::now() + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                                          std::chrono::duration<double>(period_s_));
      }
      if (!out_dir_.empty() && result_) {
        write_storage(out_dir_, *result_, options_);
        write_storage_png(out_dir_ + "/storage.png", *map_, *result_);
        context_->logger.info("wrote storage.json, storage.geojson, storage_mask.yaml and storage.png to " + out_dir_);
      }
    } catch (const std::exception& e) {
      report_failure(std::string("storage: ") + e.what());
    }
  }

  // A copy of the inputs once something changed, a map is there and `not_before` has passed (at
  // once when stopping); nullopt when stopping and nothing new is waiting.
  std::optional<Inputs> next_inputs(std::chrono::steady_clock::time_point not_before) {
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait(lock, [this] { return stopping_ || (dirty_ && inputs_.map); });
    changed_.wait_until(lock, not_before, [this] { return stopping_; });
    if (!dirty_ || !inputs_.map) return std::nullopt;
    dirty_ = false;
    return inputs_;
  }

  void suggest(const Inputs& inputs) {
    StorageResult result =
        find_storage(*inputs.map, inputs.flow, inputs.slots, options_, default_resource_limits(), inputs.paths);
    ++runs_;
    msg::StorageRegions m;
    m.robot_id(context_->robot_id);
    m.header().stamp_ns(inputs.stamp_ns);
    m.header().frame_id("map");
    to_msg(result, m);
    const bool changed = version_ == 0 || m.mask() != published_.mask() || m.used_flow() != published_.used_flow() ||
                         m.width() != published_.width() || m.height() != published_.height() ||
                         m.resolution_m() != published_.resolution_m() || m.origin() != published_.origin();
    context_->logger.info(std::to_string(result.regions.size()) + " storage regions, " +
                          format_number(result.storage_area_m2) + " m2" +
                          (result.used_flow ? "" : " (no flow yet)") + (changed ? "" : ", unchanged"));
    regions_ = result.regions.size();
    map_ = inputs.map;
    result_ = std::move(result);
    if (!changed) return;
    m.version(++version_);
    storage_writer_->write(m);
    published_ = std::move(m);
    counters_.samples_out++;
  }

  StorageOptions options_;
  double period_s_ = 5.0;
  bool use_pick_slots_ = true;
  bool use_poses_ = true;
  std::string out_dir_;
  runtime::ComponentContext* context_ = nullptr;
  std::mutex mutex_;
  std::condition_variable changed_;
  Inputs inputs_;
  bool dirty_ = false;
  bool stopping_ = false;
  std::optional<OccupancyGrid> map_;     // the map of the latest result (the worker's)
  std::optional<StorageResult> result_;
  msg::StorageRegions published_;
  std::unique_ptr<runtime::Reader<msg::DeclutteredGridPubSubType>> map_reader_;
  std::unique_ptr<runtime::Reader<msg::FlowMapPubSubType>> flow_reader_;
  std::unique_ptr<runtime::Reader<msg::PickSlotsPubSubType>> slots_reader_;
  std::unique_ptr<runtime::Reader<msg::TrajectoryPubSubType>> poses_reader_;
  std::unique_ptr<runtime::Writer<msg::StorageRegionsPubSubType>> storage_writer_;
  runtime::Worker worker_;
  std::atomic<std::uint64_t> runs_{0};
  std::atomic<std::uint64_t> regions_{0};
  std::atomic<std::uint64_t> version_{0};
};

}  // namespace

void register_storage_component(runtime::ComponentRegistry& registry) {
  registry.add("storage", "suggested temporary pallet storage from the decluttered map, the flow map and the pick-slots",
               [] { return std::make_unique<StorageNode>(); });
}

}  // namespace semmap::storage
