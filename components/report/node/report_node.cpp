// The report component: reads a robot's (or the fleet's) map topics as any fleet manager would —
// semmap/poses, occupancy, decluttered, pick_slots, flow, storage and places, keeping the latest of
// each — and at the end of the run writes one image per layer and summary.json into out_dir and
// logs a summary: counts per layer and, given the simulator's world (`truth_world`), scores against
// its truth. Publishes nothing.
#include "report_node.hpp"

#include <semmap/msg/DeclutteredGridPubSubTypes.h>
#include <semmap/msg/FlowMapPubSubTypes.h>
#include <semmap/msg/OccupancyGridPubSubTypes.h>
#include <semmap/msg/PickSlotsPubSubTypes.h>
#include <semmap/msg/PlaceCategoriesPubSubTypes.h>
#include <semmap/msg/StorageRegionsPubSubTypes.h>
#include <semmap/msg/TrajectoryPubSubTypes.h>

#include <cmath>
#include <fstream>
#include <memory>
#include <mutex>
#include <optional>

#include "declutter_convert.hpp"
#include "flow_convert.hpp"
#include "semmap/core/format.hpp"
#include "semmap/mapping/trajectory_metrics.hpp"
#include "semmap/report/report_outputs.hpp"
#include "semmap/report/truth_scores.hpp"
#include "semmap/runtime/convert.hpp"
#include "semmap/core/robot_id.hpp"
#include "semmap/runtime/reader.hpp"
#include "semmap/runtime/topics.hpp"
#include "semmap/sim/world.hpp"
#include "storage_convert.hpp"

namespace semmap::report {
namespace {

class ReportNode : public runtime::Component {
 public:
  void configure(const config::Node& params) override {
    if (params.has("robot")) {
      robot_ = params.required<std::string>("robot");
      if (robot_.empty()) params.fail("robot", "must not be empty (leave it out for the component's own robot)");
      if (auto problem = robot_id_problem(robot_)) params.fail("robot", *problem);
    }
    out_dir_ = params.resolve_path(params.required<std::string>("out_dir"));
    if (params.has("truth_world")) {
      const std::string path = params.resolve_path(params.required<std::string>("truth_world"));
      world_ = sim::build_world(sim::read_world(config::Node::load_file(path)));
    }
    align_to_ground_truth_ = params.optional("align_to_ground_truth", align_to_ground_truth_);
    if (align_to_ground_truth_ && !world_) params.fail("align_to_ground_truth", "needs truth_world");
  }

  void start(runtime::ComponentContext& context) override {
    context_ = &context;
    const std::string robot = robot_.empty() ? context.robot_id : robot_;
    map_.robot_id = robot;
    auto failed = [this](const std::string& why) { report_failure(why); };
    using namespace runtime;
    poses_reader_ = std::make_unique<Reader<msg::TrajectoryPubSubType>>(
        context, topics::kPoses,
        [this](const msg::Trajectory& m) { keep([&] { map_.keyframe_poses = from_msg(m); }); }, robot, failed);
    occupancy_reader_ = std::make_unique<Reader<msg::OccupancyGridPubSubType>>(
        context, topics::kOccupancy,
        [this](const msg::OccupancyGrid& m) {
          OccupancyGrid grid = from_msg(m);
          keep([&] {
            map_.occupancy = std::move(grid);
            map_.occupancy_version = m.version();
          });
        },
        robot, failed);
    decluttered_reader_ = std::make_unique<Reader<msg::DeclutteredGridPubSubType>>(
        context, topics::kDecluttered,
        [this](const msg::DeclutteredGrid& m) {
          OccupancyGrid grid = declutter::from_msg(m).decluttered;
          keep([&] {
            map_.decluttered = std::move(grid);
            map_.decluttered_input_version = m.input_version();
          });
        },
        robot, failed);
    slots_reader_ = std::make_unique<Reader<msg::PickSlotsPubSubType>>(
        context, topics::kPickSlots,
        [this](const msg::PickSlots& m) {
          std::vector<PickSlot> slots = from_msg(m);
          keep([&] { map_.pick_slots = std::move(slots); });
        },
        robot, failed);
    flow_reader_ = std::make_unique<Reader<msg::FlowMapPubSubType>>(
        context, topics::kFlow,
        [this](const msg::FlowMap& m) {
          flow::CliffMap flow = flow::from_msg(m);
          keep([&] { map_.flow = std::move(flow); });
        },
        robot, failed);
    storage_reader_ = std::make_unique<Reader<msg::StorageRegionsPubSubType>>(
        context, topics::kStorage,
        [this](const msg::StorageRegions& m) {
          storage::StorageResult storage = storage::from_msg(m);
          keep([&] { map_.storage = std::move(storage); });
        },
        robot, failed);
    if (align_to_ground_truth_) {
      truth_reader_ = std::make_unique<Reader<msg::TrajectoryPubSubType>>(
          context, topics::kGroundTruth,
          [this](const msg::Trajectory& m) { keep([&] { ground_truth_ = from_msg(m); }); }, robot, failed);
    }
    places_reader_ = std::make_unique<Reader<msg::PlaceCategoriesPubSubType>>(
        context, topics::kPlaces,
        [this](const msg::PlaceCategories& m) {
          PlaceSummary places{m.scans().size(), m.delta(), {m.category_sizes().begin(), m.category_sizes().end()}, {}};
          for (const msg::PlaceScan& scan : m.scans()) places.scan_categories.push_back({scan.stamp_ns(), scan.category()});
          keep([&] { map_.places = std::move(places); });
        },
        robot, failed);
    context.logger.info("reporting the semantic map of " + robot + " to " + out_dir_ +
                        (world_ ? " with scores against " + world_->world.name + "'s truth" : ""));
  }

  void stop() override {
    poses_reader_.reset();
    occupancy_reader_.reset();
    decluttered_reader_.reset();
    slots_reader_.reset();
    flow_reader_.reset();
    storage_reader_.reset();
    places_reader_.reset();
    truth_reader_.reset();
    std::lock_guard<std::mutex> lock(mutex_);
    if (context_ == nullptr) return;  // never started
    std::optional<TruthScores> scores;
    if (world_) {
      // A scoring error costs the scores, not the images and summary.
      try {
        if (const std::optional<Eigen::Isometry2d> T_world_map = map_in_world()) {
          scores = score_against_world(map_, *world_, *T_world_map);
        }
      } catch (const std::exception& e) {
        context_->logger.warn(std::string("no scores: ") + e.what());
      }
    }
    try {
      const std::vector<std::string> images = write_layer_images(out_dir_, map_);
      const std::string summary_path = out_dir_ + "/summary.json";
      std::ofstream out(summary_path);
      out << summary_json(map_, scores, images);
      if (!out) throw std::runtime_error("cannot write " + summary_path);
      context_->logger.info("semantic map of " + map_.robot_id + (world_ ? " (scored against the simulator's truth)" : "") + ":");
      for (const std::string& line : summary_lines(map_, scores)) context_->logger.info("  " + line);
      context_->logger.info("  images and summary.json in " + out_dir_);
      done_summary_ = std::to_string(images.size()) + " images and summary.json in " + out_dir_;
    } catch (const std::exception& e) {
      report_failure(std::string("report: ") + e.what());
    }
  }

  // Where the map frame lies in the world's: the world's own frame, or fitted to the ground truth of
  // the keyframes' stamps (a single robot's map frame is its first keyframe's pose).
  std::optional<Eigen::Isometry2d> map_in_world() const {
    if (!align_to_ground_truth_) return Eigen::Isometry2d::Identity();
    try {
      const Eigen::Isometry3d T = mapping::planar_alignment(map_.keyframe_poses, ground_truth_);
      Eigen::Isometry2d T_world_map = Eigen::Isometry2d::Identity();
      T_world_map.translation() = T.translation().head<2>();
      T_world_map.linear() = T.linear().topLeftCorner<2, 2>();
      return T_world_map;
    } catch (const std::exception& e) {
      context_->logger.warn("no scores: cannot align the map with the ground truth (" + std::string(e.what()) + ")");
      return std::nullopt;
    }
  }

  std::string progress() const override {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!done_summary_.empty()) return done_summary_;
    return std::to_string(counters_.samples_in.load()) + " map samples";
  }

 private:
  template <class Change>
  void keep(Change&& change) {
    std::lock_guard<std::mutex> lock(mutex_);
    change();
    counters_.samples_in++;
  }

  std::string robot_;
  std::string out_dir_;
  std::optional<sim::BuiltWorld> world_;
  bool align_to_ground_truth_ = false;
  Trajectory ground_truth_;  // the robot's, world frame (semmap/ground_truth of the simulator)
  runtime::ComponentContext* context_ = nullptr;
  mutable std::mutex mutex_;
  SemanticMap map_;
  std::string done_summary_;
  std::unique_ptr<runtime::Reader<msg::TrajectoryPubSubType>> poses_reader_;
  std::unique_ptr<runtime::Reader<msg::OccupancyGridPubSubType>> occupancy_reader_;
  std::unique_ptr<runtime::Reader<msg::DeclutteredGridPubSubType>> decluttered_reader_;
  std::unique_ptr<runtime::Reader<msg::PickSlotsPubSubType>> slots_reader_;
  std::unique_ptr<runtime::Reader<msg::FlowMapPubSubType>> flow_reader_;
  std::unique_ptr<runtime::Reader<msg::StorageRegionsPubSubType>> storage_reader_;
  std::unique_ptr<runtime::Reader<msg::PlaceCategoriesPubSubType>> places_reader_;
  std::unique_ptr<runtime::Reader<msg::TrajectoryPubSubType>> truth_reader_;
};

}  // namespace

void register_report_component(runtime::ComponentRegistry& registry) {
  registry.add("report",
               "end-of-run report of a robot's or the fleet's semantic map: one image per layer, summary.json, "
               "a summary in the log, scores against the simulator's truth",
               [] { return std::make_unique<ReportNode>(); });
}

}  // namespace semmap::report
