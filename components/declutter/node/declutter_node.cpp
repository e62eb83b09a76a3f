// The declutter component. In: semmap/occupancy (the occupancy component's 2D map, map-like). Runs
// ROSE on the newest grid at most every period_s (grids that arrive meanwhile replace each other).
// Out: semmap/decluttered (msg::DeclutteredGrid, map-like), published when the result changes; on
// stop, the tool's files (docs/formats.md, "Declutter outputs") into out_dir when given.
#include "declutter_node.hpp"

#include <semmap/msg/DeclutteredGridPubSubTypes.h>
#include <semmap/msg/OccupancyGridPubSubTypes.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <mutex>
#include <optional>

#include "declutter_convert.hpp"
#include "semmap/core/format.hpp"
#include "semmap/declutter/declutter.hpp"
#include "semmap/declutter/declutter_outputs.hpp"
#include "semmap/runtime/convert.hpp"
#include "semmap/runtime/reader.hpp"
#include "semmap/runtime/worker.hpp"
#include "semmap/runtime/writer.hpp"

namespace semmap::declutter {
namespace {

struct InputGrid {
  OccupancyGrid grid;
  std::int64_t stamp_ns = 0;
  std::uint64_t version = 0;
};

class DeclutterNode : public runtime::Component {
 public:
  void configure(const config::Node& params) override {
    options_.occupied_min_percent = params.optional("occupied_min_percent", options_.occupied_min_percent);
    options_.orientation_bins = params.optional("orientation_bins", options_.orientation_bins);
    options_.peak_height = params.optional("peak_height", options_.peak_height);
    options_.smooth = params.optional("smooth", options_.smooth);
    options_.smoothing_sigma_bins = params.optional("smoothing_sigma_bins", options_.smoothing_sigma_bins);
    options_.pair_angle_tolerance_rad = params.optional("pair_angle_tolerance_rad", options_.pair_angle_tolerance_rad);
    options_.band_half_width_cells = params.optional("band_half_width_cells", options_.band_half_width_cells);
    options_.automatic_threshold = params.optional("automatic_threshold", options_.automatic_threshold);
    options_.filter_level = params.optional("filter_level", options_.filter_level);
    params.check(options_.Validate());
    period_s_ = params.optional("period_s", period_s_);
    // A day at most: a larger period overflows the steady clock's duration (1e300 s did).
    params.check(require_in_range("period_s", period_s_, 0.0, 86400.0));
    if (params.has("out_dir")) out_dir_ = params.resolve_path(params.required<std::string>("out_dir"));
  }

  void start(runtime::ComponentContext& context) override {
    context_ = &context;
    writer_ = std::make_unique<runtime::Writer<msg::DeclutteredGridPubSubType>>(context.participant,
                                                                              runtime::topics::kDecluttered);
    reader_ = std::make_unique<runtime::Reader<msg::OccupancyGridPubSubType>>(
        context, runtime::topics::kOccupancy,
        [this](const msg::OccupancyGrid& m) {
          InputGrid input{runtime::from_msg(m), m.header().stamp_ns(), m.version()};
          {
            std::lock_guard<std::mutex> lock(mutex_);
            newest_ = std::move(input);
          }
          arrived_.notify_one();
          counters_.samples_in++;
        },
        context.robot_id, [this](const std::string& why) { report_failure(why); });
    context.logger.info("decluttering at most every " + format_number(period_s_) + " s, threshold " +
                        (options_.automatic_threshold ? "automatic" : format_number(options_.filter_level)) +
                        (out_dir_.empty() ? "" : ", writing to " + out_dir_));
    worker_.start([this] { run(); });
  }

  void stop() override {
    reader_.reset();
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stopping_ = true;  // the worker declutters a grid still waiting, publishes, writes, then ends
    }
    arrived_.notify_all();
    worker_.stop();
    writer_.reset();
  }

  std::string progress() const override {
    return std::to_string(runs_) + " runs, " + std::to_string(removed_) + " cells removed, v" + std::to_string(version_);
  }

 private:
  void run() {
    try {
      auto next_run = std::chrono::steady_clock::now();
      while (std::optional<InputGrid> input = next_grid(next_run)) {
        try {
          process(*input);
        } catch (const std::exception& e) {
          // One grid ROSE cannot take (a peer's, too large once padded) is skipped, not fatal:
          // the next grid is decluttered as usual.
          context_->drops->record(runtime::topics::kOccupancy.name, "a grid ROSE could not process",
                                  "grid v" + std::to_string(input->version) + " not decluttered: " + e.what());
        }
        next_run = std::chrono::steady_clock::now() +
                   std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(period_s_));
      }
      if (!out_dir_.empty() && last_) {
        write_declutter_outputs(out_dir_, last_->grid, *result_, options_);
        context_->logger.info("wrote decluttered.yaml, score.png, score.pgm, removed.png and rose.json to " + out_dir_);
      }
    } catch (const std::exception& e) {
      report_failure(std::string("declutter: ") + e.what());
    }
  }

  // The newest grid once `not_before` has passed, at once when stopping; nullopt when stopping
  // and no grid is waiting.
  std::optional<InputGrid> next_grid(std::chrono::steady_clock::time_point not_before) {
    std::unique_lock<std::mutex> lock(mutex_);
    arrived_.wait(lock, [this] { return stopping_ || newest_; });
    arrived_.wait_until(lock, not_before, [this] { return stopping_; });
    std::optional<InputGrid> input = std::move(newest_);
    newest_.reset();
    return input;
  }

  void process(InputGrid& input) {
    DeclutterResult result = declutter(input.grid, options_);
    ++runs_;
    msg::DeclutteredGrid m;
    to_msg(result, context_->robot_id, input.stamp_ns, input.version, m);
    std::string directions;
    for (double d : result.directions_rad) directions += " " + format_number(std::round(d * 1800 / M_PI) / 10);
    context_->logger.info(std::string(to_string(result.status)) + ": directions" + (directions.empty() ? " none" : directions) +
                          " deg, threshold " + format_number(result.threshold) + ", removed " +
                          std::to_string(result.removed_cells) + " of " + std::to_string(result.occupied_cells) +
                          " occupied (" + std::to_string(std::lround(result.timings.total_ms)) + " ms)");
    removed_ = result.removed_cells;
    const bool changed = version_ == 0 || m.cells() != published_.cells() || m.width() != published_.width() ||
                         m.height() != published_.height() || m.origin() != published_.origin() ||
                         m.directions_rad() != published_.directions_rad();
    result_ = std::move(result);
    last_ = std::move(input);
    if (!changed) return;
    m.version(++version_);
    writer_->write(m);
    published_ = std::move(m);
    counters_.samples_out++;
  }

  RoseOptions options_;
  double period_s_ = 5.0;
  std::string out_dir_;
  runtime::ComponentContext* context_ = nullptr;
  std::mutex mutex_;
  std::condition_variable arrived_;
  std::optional<InputGrid> newest_;  // older grids not yet decluttered are dropped: only the newest counts
  bool stopping_ = false;
  std::optional<InputGrid> last_;        // the input of the latest result
  std::optional<DeclutterResult> result_;
  msg::DeclutteredGrid published_;
  std::unique_ptr<runtime::Reader<msg::OccupancyGridPubSubType>> reader_;
  std::unique_ptr<runtime::Writer<msg::DeclutteredGridPubSubType>> writer_;
  runtime::Worker worker_;
  std::atomic<std::uint64_t> runs_{0};
  std::atomic<std::uint64_t> removed_{0};
  std::atomic<std::uint64_t> version_{0};
};

}  // namespace

void register_declutter_component(runtime::ComponentRegistry& registry) {
  registry.add("declutter", "ROSE decluttering of the occupancy component's 2D map",
               [] { return std::make_unique<DeclutterNode>(); });
}

}  // namespace semmap::declutter
