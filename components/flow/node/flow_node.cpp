// The flow component. In: semmap/people (detections in the map frame, no identities). The tracker
// gives each detection a speed and heading; the observations accumulate, and at most every
// period_s the CLiFF-map is refitted on all of them and published on semmap/flow (map-like). On
// stop: out_dir/cliff.csv and out_dir/flow.png when out_dir is given.
#include "flow_node.hpp"

#include <semmap/msg/FlowMapPubSubTypes.h>
#include <semmap/msg/PeoplePubSubTypes.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <filesystem>
#include <mutex>

#include "flow_convert.hpp"
#include "semmap/core/format.hpp"
#include "semmap/flow/build_cliff_map.hpp"
#include "semmap/flow/cliff_render.hpp"
#include "semmap/flow/detection_tracker.hpp"
#include "semmap/runtime/reader.hpp"
#include "semmap/runtime/topics.hpp"
#include "semmap/runtime/worker.hpp"
#include "semmap/runtime/writer.hpp"

namespace semmap::flow {
namespace {

class FlowNode : public runtime::Component {
 public:
  void configure(const config::Node& params) override {
    options_.grid_m = params.optional("grid_m", options_.grid_m);
    options_.radius_m = params.optional("radius_m", options_.radius_m);
    options_.min_observations = params.optional("min_observations", options_.min_observations);
    options_.still_speed_mps = params.optional("still_speed_mps", options_.still_speed_mps);
    params.check(options_.Validate());
    tracker_options_.gate_m = params.optional("gate_m", tracker_options_.gate_m);
    tracker_options_.max_coast_s = params.optional("max_coast_s", tracker_options_.max_coast_s);
    tracker_options_.velocity_window_s = params.optional("velocity_window_s", tracker_options_.velocity_window_s);
    params.check(tracker_options_.Validate());
    period_s_ = params.optional("period_s", period_s_);
    // A day at most: a larger period overflows the steady clock's duration (1e300 s did).
    params.check(require_in_range("period_s", period_s_, 0.0, 86400.0));
    max_observations_ = params.optional("max_observations", max_observations_);
    params.check(require_positive("max_observations", max_observations_));
    if (params.has("out_dir")) out_dir_ = params.resolve_path(params.required<std::string>("out_dir"));
    tracker_ = DetectionTracker(tracker_options_);
  }

  void start(runtime::ComponentContext& context) override {
    context_ = &context;
    flow_writer_ = std::make_unique<runtime::Writer<msg::FlowMapPubSubType>>(context.participant, runtime::topics::kFlow);
    people_reader_ = std::make_unique<runtime::Reader<msg::PeopleDetectionsPubSubType>>(
        context, runtime::topics::kPeople,
        [this](const msg::PeopleDetections& m) {
          std::vector<Eigen::Vector2d> detections;
          for (const auto& d : m.detections()) detections.emplace_back(d.x(), d.y());
          const double stamp_s = static_cast<double>(m.header().stamp_ns()) * 1e-9;
          std::lock_guard<std::mutex> lock(mutex_);
          std::vector<PersonObservation> tracked = tracker_.update(stamp_s, detections);
          observations_.insert(observations_.end(), tracked.begin(), tracked.end());
          // The map does not depend on time; past the cap the oldest half goes (memory stays bounded).
          if (observations_.size() > static_cast<std::size_t>(max_observations_)) {
            observations_.erase(observations_.begin(), observations_.begin() + static_cast<std::ptrdiff_t>(observations_.size() / 2));
          }
          newest_stamp_ns_ = m.header().stamp_ns();
          fresh_ += tracked.size();
          counters_.samples_in++;
        },
        context.robot_id, [this](const std::string& why) { report_failure(why); });
    context.logger.info("CLiFF-map on a " + format_number(options_.grid_m) + " m grid, refitted at most every " +
                        format_number(period_s_) + " s" + (out_dir_.empty() ? "" : ", writing to " + out_dir_));
    worker_.start([this] { run(); });
  }

  void stop() override {
    people_reader_.reset();
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stopping_ = true;
    }
    wake_.notify_all();
    worker_.stop();
    flow_writer_.reset();
  }

  std::string progress() const override {
    return std::to_string(observations_total_) + " tracked observations, " + std::to_string(locations_) + " locations, v" +
           std::to_string(version_);
  }

 private:
  void run() {
    try {
      std::optional<CliffMap> last;
      while (true) {
        std::vector<PersonObservation> batch;
        std::int64_t stamp_ns = 0;
        bool stopping = false;
        {
          std::unique_lock<std::mutex> lock(mutex_);
          wake_.wait_for(lock, std::chrono::duration<double>(period_s_), [this] { return stopping_; });
          stopping = stopping_;
          if (fresh_ > 0) {
            batch = observations_;
            stamp_ns = newest_stamp_ns_;
            fresh_ = 0;
          }
        }
        if (!batch.empty()) last = fit(batch, stamp_ns);
        if (stopping) break;
      }
      if (!out_dir_.empty() && last && !last->locations.empty()) {
        std::filesystem::create_directories(out_dir_);
        write_cliff_csv(out_dir_ + "/cliff.csv", *last);
        CliffRenderOptions render;
        render.title = "semmap flow: " + context_->robot_id;
        write_cliff_png(out_dir_ + "/flow.png", *last, render);
        context_->logger.info("wrote cliff.csv and flow.png to " + out_dir_);
      }
    } catch (const std::exception& e) {
      report_failure(std::string("flow: ") + e.what());
    }
  }

  CliffMap fit(const std::vector<PersonObservation>& observations, std::int64_t stamp_ns) {
    CliffBuild b = build_cliff_map(observations, options_);
    msg::FlowMap m;
    to_msg(b.map, context_->robot_id, stamp_ns, static_cast<std::uint32_t>(++version_), observations.size(), m);
    flow_writer_->write(m);
    counters_.samples_out++;
    observations_total_ = observations.size();
    locations_ = b.map.locations.size();
    context_->logger.info(std::to_string(b.map.locations.size()) + " locations, " + std::to_string(b.map.component_count()) +
                          " components from " + std::to_string(observations.size()) + " tracked observations (" +
                          std::to_string(static_cast<long>(b.time_ms)) + " ms)");
    return std::move(b.map);
  }

  CliffOptions options_;
  TrackerOptions tracker_options_;
  DetectionTracker tracker_;
  double period_s_ = 10.0;
  int max_observations_ = 1000000;
  std::string out_dir_;
  runtime::ComponentContext* context_ = nullptr;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::vector<PersonObservation> observations_;
  std::int64_t newest_stamp_ns_ = 0;
  std::size_t fresh_ = 0;  // observations since the last fit
  bool stopping_ = false;
  std::unique_ptr<runtime::Reader<msg::PeopleDetectionsPubSubType>> people_reader_;
  std::unique_ptr<runtime::Writer<msg::FlowMapPubSubType>> flow_writer_;
  runtime::Worker worker_;
  std::atomic<std::uint64_t> observations_total_{0};
  std::atomic<std::uint64_t> locations_{0};
  std::atomic<std::uint64_t> version_{0};
};

}  // namespace

void register_flow_component(runtime::ComponentRegistry& registry) {
  registry.add("flow", "CLiFF-map of people's motion from the people detections (tracked, then fitted)",
               [] { return std::make_unique<FlowNode>(); });
}

}  // namespace semmap::flow
