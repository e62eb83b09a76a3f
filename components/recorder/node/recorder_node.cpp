// The recorder component: writes what arrives on the named topics to disk, per robot:
// point clouds as PCD + index.csv, trajectories and keyframe poses as TUM, status as CSV, the
// occupancy and the decluttered grid as map_server YAML + PGM (the latest), pick-slots as pick-slot
// JSON, the flow map as CLiFF-map CSV, storage regions and place categories as JSON (each the latest), and for each of
// these one CSV line per version.
#include "recorder_node.hpp"

#include <semmap/msg/DeclutteredGridPubSubTypes.h>
#include <semmap/msg/FlowMapPubSubTypes.h>
#include <semmap/msg/KeyframePubSubTypes.h>
#include <semmap/msg/OccupancyGridPubSubTypes.h>
#include <semmap/msg/OdometryPubSubTypes.h>
#include <semmap/msg/PeoplePubSubTypes.h>
#include <semmap/msg/PickSlotsPubSubTypes.h>
#include <semmap/msg/PointCloudPubSubTypes.h>
#include <semmap/msg/StatusPubSubTypes.h>
#include <semmap/msg/PlaceCategoriesPubSubTypes.h>
#include <semmap/msg/StorageRegionsPubSubTypes.h>
#include <semmap/msg/TrajectoryPubSubTypes.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "declutter_convert.hpp"
#include "flow_convert.hpp"
#include "semmap/core/format.hpp"
#include "semmap/core/map_server.hpp"
#include "semmap/core/pick_slots.hpp"
#include "semmap/core/tum.hpp"
#include "semmap/recorder/cloud_log.hpp"
#include "semmap/recorder/recorder_options.hpp"
#include "semmap/recorder/recording_folder.hpp"
#include "semmap/recorder/text_log.hpp"
#include "semmap/runtime/convert.hpp"
#include "semmap/runtime/reader.hpp"

namespace semmap::recorder {
namespace {

std::string leaf(const std::string& topic) { return topic.substr(topic.find_last_of('/') + 1); }

// The inside of a quoted CSV field: quotes doubled.
std::string csv_quoted(const std::string& text) {
  std::string out;
  for (char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out;
}

// The regions and areas of a StorageRegions sample, in storage.json's names (docs/formats.md).
std::string storage_regions_json(const msg::StorageRegions& m) {
  nlohmann::ordered_json out;
  out["frame"] = m.header().frame_id();
  out["version"] = m.version();
  out["used_flow"] = m.used_flow();
  out["busy_intensity_threshold"] = m.busy_intensity_threshold();
  out["traversable_area_m2"] = m.traversable_area_m2();
  out["busy_area_m2"] = m.busy_area_m2();
  out["storage_area_m2"] = m.storage_area_m2();
  out["regions"] = nlohmann::ordered_json::array();
  for (const msg::StorageRegion& region : m.regions()) {
    nlohmann::ordered_json polygon = nlohmann::ordered_json::array();
    for (const msg::Point2& p : region.polygon()) polygon.push_back({p.x(), p.y()});
    out["regions"].push_back({{"id", region.id()},
                              {"area_m2", region.area_m2()},
                              {"centroid", {region.centroid().x(), region.centroid().y()}},
                              {"polygon", polygon}});
  }
  return out.dump(1) + "\n";
}

// The categories of a PlaceCategories sample, in places.json's names (docs/formats.md); scans by seq.
std::string place_categories_json(const msg::PlaceCategories& m) {
  nlohmann::ordered_json out;
  out["version"] = m.version();
  out["delta"] = m.delta();
  out["category_count"] = m.category_count();
  out["category_sizes"] = m.category_sizes();
  out["scans"] = nlohmann::ordered_json::array();
  for (const msg::PlaceScan& scan : m.scans()) {
    std::vector<int> path(scan.path().begin(), scan.path().end());
    out["scans"].push_back({{"seq", scan.seq()}, {"stamp_ns", scan.stamp_ns()}, {"category", scan.category()}, {"path", path}});
  }
  return out.dump(1) + "\n";
}

// Replaces path's content whole (a reader never sees half a file from an earlier, longer write).
void write_text_file(const std::string& path, const std::string& text) {
  const std::string partial = path + ".partial";
  {
    std::ofstream out(partial);
    if (!out) throw std::runtime_error(partial + ": cannot open for writing");
    out << text;
    if (!out) throw std::runtime_error(partial + ": write failed");
  }
  std::filesystem::rename(partial, path);
}

class RecorderNode : public runtime::Component {
 public:
  void configure(const config::Node& params) override {
    options_ = read_recorder_options(params);
    for (std::size_t i = 0; i < options_.topics.size(); ++i) {
      if (!runtime::find_known_topic(options_.topics[i].topic)) {
        std::string known;
        for (const auto& t : runtime::known_topics()) known += " " + t.spec.name;
        params.fail("topics[" + std::to_string(i) + "].topic",
                    "unknown topic '" + options_.topics[i].topic + "' (known:" + known + ")");
      }
    }
    try {
      const char* run_id = std::getenv("SEMMAP_RUN_ID");
      RecordingFolder(options_.out_dir, options_.replace_previous, run_id ? run_id : "").check();  // reads only
    } catch (const RecordingFolderError& e) {
      params.fail("out_dir", e.what());
    }
  }

  void start(runtime::ComponentContext& context) override {
    context_ = &context;
    const char* run_id = std::getenv("SEMMAP_RUN_ID");  // set by semmap-launch for its children
    folder_ = std::make_unique<RecordingFolder>(options_.out_dir, options_.replace_previous, run_id ? run_id : "");
    folder_->claim();
    const std::optional<std::string> filter =
        options_.all_robots ? std::nullopt : std::optional<std::string>(context.robot_id);
    auto on_error = [this](const std::string& why) { report_failure(why); };
    for (const RecordedTopic& recorded : options_.topics) {
      runtime::KnownTopic known = *runtime::find_known_topic(recorded.topic);
      if (!recorded.qos.empty()) known.spec.qos_profile = recorded.qos;
      const std::string name = leaf(recorded.topic);
      switch (known.kind) {
        case runtime::MessageKind::kPointCloud:
          cloud_readers_.push_back(std::make_unique<runtime::Reader<msg::PointCloudPubSubType>>(
              context, known.spec,
              [this, name, write = recorded.write_clouds](const msg::PointCloud& m) {
                if (!robot_folder_ok(m.robot_id())) return;
                cloud_log(m.robot_id(), name, write).add(runtime::from_msg(m));
                counters_.samples_in++;
              },
              filter, on_error));
          break;
        case runtime::MessageKind::kTrajectory:
          trajectory_readers_.push_back(std::make_unique<runtime::Reader<msg::TrajectoryPubSubType>>(
              context, known.spec,
              [this, name](const msg::Trajectory& m) {
                if (!robot_folder_ok(m.robot_id())) return;
                // Map-like: each sample replaces the whole trajectory.
                write_tum(robot_dir(m.robot_id()) + "/" + name + ".tum", runtime::from_msg(m));
                counters_.samples_in++;
              },
              filter, on_error));
          break;
        case runtime::MessageKind::kKeyframe:
          keyframe_readers_.push_back(std::make_unique<runtime::Reader<msg::KeyframePubSubType>>(
              context, known.spec,
              [this, name, write = recorded.write_clouds](const msg::Keyframe& m) {
                if (!robot_folder_ok(m.robot_id())) return;
                std::lock_guard<std::mutex> lock(mutex_);
                Trajectory& poses = keyframe_poses_[m.robot_id()];
                poses.push_back({m.header().stamp_ns(), runtime::from_msg(m.pose())});
                write_tum(robot_dir(m.robot_id()) + "/" + name + ".tum", poses);
                cloud_log_locked(m.robot_id(), name, write).add(runtime::from_msg(m.cloud()));
                counters_.samples_in++;
              },
              filter, on_error));
          break;
        case runtime::MessageKind::kOdometry:
          odometry_readers_.push_back(std::make_unique<runtime::Reader<msg::OdometryPubSubType>>(
              context, known.spec,
              [this, name](const msg::Odometry& m) {
                if (!robot_folder_ok(m.robot_id())) return;
                text_log(m.robot_id(), name + ".tum", "# timestamp tx ty tz qx qy qz qw (frame " + m.header().frame_id() + ")")
                    .append(tum_line({m.header().stamp_ns(), runtime::from_msg(m.pose())}));
                counters_.samples_in++;
              },
              filter, on_error));
          break;
        case runtime::MessageKind::kPeople:
          people_readers_.push_back(std::make_unique<runtime::Reader<msg::PeopleDetectionsPubSubType>>(
              context, known.spec,
              [this, name](const msg::PeopleDetections& m) {
                if (!robot_folder_ok(m.robot_id())) return;
                TextLog& log = text_log(m.robot_id(), name + ".csv", "stamp_ns,x,y,confidence");
                for (const msg::PersonDetection& d : m.detections()) {
                  log.append(std::to_string(m.header().stamp_ns()) + "," + std::to_string(d.x()) + "," +
                             std::to_string(d.y()) + "," + std::to_string(d.confidence()));
                }
                counters_.samples_in++;
              },
              filter, on_error));
          break;
        case runtime::MessageKind::kOccupancyGrid:
          grid_readers_.push_back(std::make_unique<runtime::Reader<msg::OccupancyGridPubSubType>>(
              context, known.spec,
              [this, name](const msg::OccupancyGrid& m) {
                if (!robot_folder_ok(m.robot_id())) return;
                const OccupancyGrid grid = runtime::from_msg(m);
                std::size_t occupied = 0, free = 0;
                for (auto c : grid.cells) {
                  occupied += c == OccupancyGrid::kOccupied;
                  free += c == OccupancyGrid::kFree;
                }
                {
                  std::lock_guard<std::mutex> lock(mutex_);
                  write_map_server(robot_dir(m.robot_id()) + "/" + name + ".yaml", grid);  // map-like: the latest
                }
                text_log(m.robot_id(), name + ".csv", "stamp_ns,version,width,height,keyframes,occupied_cells,free_cells")
                    .append(std::to_string(m.header().stamp_ns()) + "," + std::to_string(m.version()) + "," +
                            std::to_string(grid.width) + "," + std::to_string(grid.height) + "," +
                            std::to_string(m.keyframes()) + "," + std::to_string(occupied) + "," + std::to_string(free));
                counters_.samples_in++;
              },
              filter, on_error));
          break;
        case runtime::MessageKind::kPickSlots:
          slots_readers_.push_back(std::make_unique<runtime::Reader<msg::PickSlotsPubSubType>>(
              context, known.spec,
              [this, name](const msg::PickSlots& m) {
                if (!robot_folder_ok(m.robot_id())) return;
                const std::vector<PickSlot> slots = runtime::from_msg(m);
                {
                  std::lock_guard<std::mutex> lock(mutex_);
                  write_pick_slots(robot_dir(m.robot_id()) + "/" + name + ".json", slots);  // map-like: the latest
                }
                text_log(m.robot_id(), name + ".csv", "stamp_ns,version,site,slots,racks")
                    .append(std::to_string(m.header().stamp_ns()) + "," + std::to_string(m.version()) + ",\"" +
                            csv_quoted(m.site()) + "\"," + std::to_string(slots.size()) + "," +
                            std::to_string(m.racks().size()));
                counters_.samples_in++;
              },
              filter, on_error));
          break;
        case runtime::MessageKind::kDeclutteredGrid:
          decluttered_readers_.push_back(std::make_unique<runtime::Reader<msg::DeclutteredGridPubSubType>>(
              context, known.spec,
              [this, name](const msg::DeclutteredGrid& m) {
                if (!robot_folder_ok(m.robot_id())) return;
                const OccupancyGrid grid = declutter::from_msg(m).decluttered;
                {
                  std::lock_guard<std::mutex> lock(mutex_);
                  write_map_server(robot_dir(m.robot_id()) + "/" + name + ".yaml", grid);  // map-like: the latest
                }
                text_log(m.robot_id(), name + ".csv",
                         "stamp_ns,version,input_version,width,height,threshold,occupied_cells,removed_cells")
                    .append(std::to_string(m.header().stamp_ns()) + "," + std::to_string(m.version()) + "," +
                            std::to_string(m.input_version()) + "," + std::to_string(grid.width) + "," +
                            std::to_string(grid.height) + "," + format_number(m.threshold()) + "," +
                            std::to_string(m.occupied_cells()) + "," + std::to_string(m.removed_cells()));
                counters_.samples_in++;
              },
              filter, on_error));
          break;
        case runtime::MessageKind::kFlowMap:
          flow_readers_.push_back(std::make_unique<runtime::Reader<msg::FlowMapPubSubType>>(
              context, known.spec,
              [this, name](const msg::FlowMap& m) {
                if (!robot_folder_ok(m.robot_id())) return;
                const flow::CliffMap map = flow::from_msg(m);
                {
                  std::lock_guard<std::mutex> lock(mutex_);
                  // map-like: the latest, in the CLiFF-map CSV the flow component writes (cliff.csv)
                  flow::write_cliff_csv(robot_dir(m.robot_id()) + "/" + name + "_cliff.csv", map);
                }
                text_log(m.robot_id(), name + ".csv", "stamp_ns,version,locations,components,observations")
                    .append(std::to_string(m.header().stamp_ns()) + "," + std::to_string(m.version()) + "," +
                            std::to_string(map.locations.size()) + "," + std::to_string(map.component_count()) + "," +
                            std::to_string(m.observations()));
                counters_.samples_in++;
              },
              filter, on_error));
          break;
        case runtime::MessageKind::kStorageRegions:
          storage_readers_.push_back(std::make_unique<runtime::Reader<msg::StorageRegionsPubSubType>>(
              context, known.spec,
              [this, name](const msg::StorageRegions& m) {
                if (!robot_folder_ok(m.robot_id())) return;
                {
                  std::lock_guard<std::mutex> lock(mutex_);
                  write_text_file(robot_dir(m.robot_id()) + "/" + name + ".json", storage_regions_json(m));  // the latest
                }
                text_log(m.robot_id(), name + ".csv", "stamp_ns,version,regions,storage_area_m2,used_flow")
                    .append(std::to_string(m.header().stamp_ns()) + "," + std::to_string(m.version()) + "," +
                            std::to_string(m.regions().size()) + "," + format_number(m.storage_area_m2()) + "," +
                            (m.used_flow() ? "1" : "0"));
                counters_.samples_in++;
              },
              filter, on_error));
          break;
        case runtime::MessageKind::kPlaceCategories:
          places_readers_.push_back(std::make_unique<runtime::Reader<msg::PlaceCategoriesPubSubType>>(
              context, known.spec,
              [this, name](const msg::PlaceCategories& m) {
                if (!robot_folder_ok(m.robot_id())) return;
                {
                  std::lock_guard<std::mutex> lock(mutex_);
                  write_text_file(robot_dir(m.robot_id()) + "/" + name + ".json", place_categories_json(m));  // the latest
                }
                text_log(m.robot_id(), name + ".csv", "stamp_ns,version,scans,categories")
                    .append(std::to_string(m.header().stamp_ns()) + "," + std::to_string(m.version()) + "," +
                            std::to_string(m.scans().size()) + "," + std::to_string(m.category_count()));
                counters_.samples_in++;
              },
              filter, on_error));
          break;
        case runtime::MessageKind::kStatus:
          status_readers_.push_back(std::make_unique<runtime::Reader<msg::StatusPubSubType>>(
              context, known.spec,
              [this](const msg::Status& m) {
                std::lock_guard<std::mutex> lock(mutex_);
                if (!status_csv_.is_open()) {
                  status_csv_.open(folder_->top_level_file("status.csv"));
                  status_csv_ << "stamp_ns,robot_id,component,type,state,samples_in,samples_out,message\n";
                }
                status_csv_ << m.header().stamp_ns() << ',' << m.robot_id() << ',' << m.component_name() << ','
                            << m.type() << ',' << static_cast<int>(m.state()) << ',' << m.samples_in() << ','
                            << m.samples_out() << ",\"" << csv_quoted(m.message()) << "\"\n" << std::flush;
                counters_.samples_in++;
              },
              std::nullopt, on_error));
          break;
      }
    }
    context.logger.info("recording " + std::to_string(options_.topics.size()) + " topic(s) to " + options_.out_dir);
  }

  void stop() override {
    // Readers go first, so no callback runs while the logs are flushed.
    cloud_readers_.clear();
    trajectory_readers_.clear();
    keyframe_readers_.clear();
    status_readers_.clear();
    odometry_readers_.clear();
    people_readers_.clear();
    grid_readers_.clear();
    slots_readers_.clear();
    decluttered_readers_.clear();
    flow_readers_.clear();
    storage_readers_.clear();
    places_readers_.clear();
    std::lock_guard<std::mutex> lock(mutex_);
    for (auto& [key, log] : cloud_logs_) log->flush();
    if (status_csv_.is_open()) status_csv_.flush();
  }

  std::string progress() const override {
    return "recorded " + std::to_string(counters_.samples_in) + " samples to " + options_.out_dir;
  }

 private:
  std::string robot_dir(const std::string& robot_id) { return folder_->robot_dir(robot_id); }

  // False (logged once per robot, counted as dropped) when the robot's folder is not this
  // recording's to write: a foreign or earlier folder of that name is never mixed into.
  bool robot_folder_ok(const std::string& robot_id) {
    try {
      folder_->robot_dir(robot_id);
      return true;
    } catch (const RecordingFolderError& e) {
      context_->drops->record("recorder", "robot folder " + robot_id, e.what());
      return false;
    }
  }

  CloudLog& cloud_log(const std::string& robot_id, const std::string& topic, bool write_clouds) {
    std::lock_guard<std::mutex> lock(mutex_);
    return cloud_log_locked(robot_id, topic, write_clouds);
  }

  CloudLog& cloud_log_locked(const std::string& robot_id, const std::string& topic, bool write_clouds) {
    const std::string key = robot_id + "/" + topic;
    auto it = cloud_logs_.find(key);
    if (it == cloud_logs_.end()) {
      // Constructed before insertion: a directory that cannot be made leaves no empty entry.
      auto log = std::make_unique<CloudLog>(robot_dir(robot_id) + "/" + topic, write_clouds);
      it = cloud_logs_.emplace(key, std::move(log)).first;
    }
    return *it->second;
  }

  TextLog& text_log(const std::string& robot_id, const std::string& file, const std::string& header) {
    std::lock_guard<std::mutex> lock(mutex_);
    const std::string key = robot_id + "/" + file;
    auto it = text_logs_.find(key);
    if (it == text_logs_.end()) {
      auto log = std::make_unique<TextLog>(robot_dir(robot_id) + "/" + file, header);
      it = text_logs_.emplace(key, std::move(log)).first;
    }
    return *it->second;
  }

  RecorderOptions options_;
  std::unique_ptr<RecordingFolder> folder_;
  runtime::ComponentContext* context_ = nullptr;
  std::mutex mutex_;
  std::map<std::string, std::unique_ptr<TextLog>> text_logs_;
  std::map<std::string, std::unique_ptr<CloudLog>> cloud_logs_;
  std::map<std::string, Trajectory> keyframe_poses_;
  std::ofstream status_csv_;
  std::vector<std::unique_ptr<runtime::Reader<msg::PointCloudPubSubType>>> cloud_readers_;
  std::vector<std::unique_ptr<runtime::Reader<msg::TrajectoryPubSubType>>> trajectory_readers_;
  std::vector<std::unique_ptr<runtime::Reader<msg::KeyframePubSubType>>> keyframe_readers_;
  std::vector<std::unique_ptr<runtime::Reader<msg::StatusPubSubType>>> status_readers_;
  std::vector<std::unique_ptr<runtime::Reader<msg::OdometryPubSubType>>> odometry_readers_;
  std::vector<std::unique_ptr<runtime::Reader<msg::PeopleDetectionsPubSubType>>> people_readers_;
  std::vector<std::unique_ptr<runtime::Reader<msg::OccupancyGridPubSubType>>> grid_readers_;
  std::vector<std::unique_ptr<runtime::Reader<msg::PickSlotsPubSubType>>> slots_readers_;
  std::vector<std::unique_ptr<runtime::Reader<msg::DeclutteredGridPubSubType>>> decluttered_readers_;
  std::vector<std::unique_ptr<runtime::Reader<msg::FlowMapPubSubType>>> flow_readers_;
  std::vector<std::unique_ptr<runtime::Reader<msg::StorageRegionsPubSubType>>> storage_readers_;
  std::vector<std::unique_ptr<runtime::Reader<msg::PlaceCategoriesPubSubType>>> places_readers_;
};

}  // namespace

void register_recorder_component(runtime::ComponentRegistry& registry) {
  registry.add("recorder", "writes named topics to disk (PCD + index.csv per cloud topic, TUM for poses)",
               [] { return std::make_unique<RecorderNode>(); });
}

}  // namespace semmap::recorder
