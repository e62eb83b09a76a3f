// The shelves component. In: semmap/map_cloud (the pose graph's assembled map, map-like). Runs
// detect_shelves on the newest map, at most every period_s (a detection takes seconds; maps that
// arrive meanwhile replace each other). Out: semmap/pick_slots (map-like), published when the
// detection changes; on stop, out_dir/slots.json + .geojson and overlay.png when out_dir is given.
#include "shelves_node.hpp"

#include <semmap/msg/PickSlotsPubSubTypes.h>
#include <semmap/msg/PointCloudPubSubTypes.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <filesystem>
#include <mutex>
#include <optional>

#include "semmap/core/format.hpp"
#include "semmap/core/pick_slots.hpp"
#include "semmap/runtime/convert.hpp"
#include "semmap/runtime/reader.hpp"
#include "semmap/runtime/worker.hpp"
#include "semmap/runtime/writer.hpp"
#include "semmap/shelves/shelf_detector.hpp"
#include "semmap/shelves/shelves_render.hpp"
#include "semmap/shelves/site_profile.hpp"

namespace semmap::shelves {
namespace {

void to_msg(const std::vector<RackDetection>& racks, msg::PickSlots& out) {
  out.racks().resize(racks.size());
  for (std::size_t i = 0; i < racks.size(); ++i) {
    const RackDetection& r = racks[i];
    msg::Rack& m = out.racks()[i];
    m.name(r.name);
    m.center_x(r.center_m.x());
    m.center_y(r.center_m.y());
    m.yaw(r.yaw_rad);
    m.length(r.length_m);
    m.depth(r.depth_m);
    m.double_sided(r.double_sided);
    m.bays(static_cast<std::uint32_t>(r.bays));
    m.pole_spacing(r.pole_spacing_m);
  }
}

class ShelvesNode : public runtime::Component {
 public:
  void configure(const config::Node& params) override {
    if (params.has("site")) {
      const std::string path = params.resolve_path(params.required<std::string>("site"));
      try {
        site_ = read_site_profile(path);
      } catch (const config::ConfigError& e) {
        params.fail("site", e.what());  // both places: the launch config's key and the profile's
      }
      for (const char* key : {"name", "pallet"}) {
        if (params.has(key)) params.fail(key, "give a site profile or its keys inline, not both");
      }
    } else {
      if (!params.has("name") && !params.has("pallet")) {
        params.fail("site", "missing: a site profile, or its keys (name, pallet, ...) inline");
      }
      site_.name = params.required<std::string>("name");
      read_shelf_options(params, site_.options);
    }
    period_s_ = params.optional("period_s", period_s_);
    // A day at most: a larger period overflows the steady clock's duration (1e300 s did).
    params.check(require_in_range("period_s", period_s_, 0.0, 86400.0));
    if (params.has("out_dir")) out_dir_ = params.resolve_path(params.required<std::string>("out_dir"));
  }

  void start(runtime::ComponentContext& context) override {
    context_ = &context;
    slots_writer_ = std::make_unique<runtime::Writer<msg::PickSlotsPubSubType>>(context.participant,
                                                                                runtime::topics::kPickSlots);
    map_reader_ = std::make_unique<runtime::Reader<msg::PointCloudPubSubType>>(
        context, runtime::topics::kMapCloud,
        [this](const msg::PointCloud& m) {
          PointCloud map = runtime::from_msg(m);
          {
            std::lock_guard<std::mutex> lock(mutex_);
            newest_map_ = std::move(map);
          }
          map_arrived_.notify_one();
          counters_.samples_in++;
        },
        context.robot_id, [this](const std::string& why) { report_failure(why); });
    context.logger.info("site " + site_.name + ", detecting at most every " + format_number(period_s_) + " s" +
                        (out_dir_.empty() ? "" : ", writing to " + out_dir_));
    worker_.start([this] { run(); });
  }

  void stop() override {
    map_reader_.reset();
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stopping_ = true;  // the worker detects on a map still waiting, publishes, writes, then ends
    }
    map_arrived_.notify_all();
    worker_.stop();
    slots_writer_.reset();
  }

  std::string progress() const override {
    return std::to_string(detections_) + " detections, " + std::to_string(slots_) + " pick-slots, v" +
           std::to_string(version_);
  }

 private:
  void run() {
    try {
      auto next_detection = std::chrono::steady_clock::now();
      while (std::optional<PointCloud> map = next_map(next_detection)) {
        detect(*map);
        next_detection = std::chrono::steady_clock::now() +
                         std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                             std::chrono::duration<double>(period_s_));
      }
      if (!out_dir_.empty() && detection_) write_outputs();
    } catch (const std::exception& e) {
      report_failure(std::string("shelves: ") + e.what());
    }
  }

  // The newest map once `not_before` has passed, at once when stopping; nullopt when stopping and
  // no map is waiting.
  std::optional<PointCloud> next_map(std::chrono::steady_clock::time_point not_before) {
    std::unique_lock<std::mutex> lock(mutex_);
    map_arrived_.wait(lock, [this] { return stopping_ || newest_map_; });
    map_arrived_.wait_until(lock, not_before, [this] { return stopping_; });
    std::optional<PointCloud> map = std::move(newest_map_);
    newest_map_.reset();
    return map;
  }

  void detect(const PointCloud& map) {
    ShelfDetection detection = detect_shelves(map, site_.options);
    ++detections_;
    msg::PickSlots m;
    runtime::to_msg(detection.slots, context_->robot_id, map.stamp_ns, m);
    to_msg(detection.racks, m);
    m.site(site_.name);
    const bool changed = version_ == 0 || m.slots() != published_.slots() || m.racks() != published_.racks();
    context_->logger.info(std::to_string(detection.racks.size()) + " racks, " + std::to_string(detection.slots.size()) +
                          " pick-slots in a map of " + std::to_string(map.size()) + " points (" +
                          std::to_string(std::lround(detection.time_ms)) + " ms)" + (changed ? "" : ", unchanged"));
    slots_ = detection.slots.size();
    detection_ = std::move(detection);
    if (!changed) return;
    m.version(++version_);
    slots_writer_->write(m);
    published_ = std::move(m);
    counters_.samples_out++;
  }

  void write_outputs() {
    std::filesystem::create_directories(out_dir_);
    write_pick_slots(out_dir_ + "/slots.json", detection_->slots);
    write_shelves_png(out_dir_ + "/overlay.png", *detection_, detection_->slots);
    context_->logger.info("wrote slots.json, slots.geojson and overlay.png to " + out_dir_);
  }

  SiteProfile site_;
  double period_s_ = 10.0;
  std::string out_dir_;
  runtime::ComponentContext* context_ = nullptr;
  std::mutex mutex_;
  std::condition_variable map_arrived_;
  std::optional<PointCloud> newest_map_;  // older maps not yet detected on are dropped: only the newest counts
  bool stopping_ = false;
  std::optional<ShelfDetection> detection_;  // the latest
  msg::PickSlots published_;
  std::unique_ptr<runtime::Reader<msg::PointCloudPubSubType>> map_reader_;
  std::unique_ptr<runtime::Writer<msg::PickSlotsPubSubType>> slots_writer_;
  runtime::Worker worker_;
  std::atomic<std::uint64_t> detections_{0};
  std::atomic<std::uint64_t> slots_{0};
  std::atomic<std::uint64_t> version_{0};
};

}  // namespace

void register_shelves_component(runtime::ComponentRegistry& registry) {
  registry.add("shelves", "racks and pick-slots detected in the pose graph's map cloud",
               [] { return std::make_unique<ShelvesNode>(); });
}

}  // namespace semmap::shelves
