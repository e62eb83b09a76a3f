// The player component: publishes a scan sequence on semmap/scans at a fixed rate, and its ground
// truth (when it has one) once on semmap/ground_truth. It converts and publishes; loading and
// timing decisions come from the player library and its options.
#include "player_node.hpp"

#include <semmap/msg/PointCloudPubSubTypes.h>
#include <semmap/msg/TrajectoryPubSubTypes.h>

#include <atomic>
#include <chrono>

#include "semmap/core/format.hpp"
#include "semmap/player/scan_source.hpp"
#include "semmap/runtime/convert.hpp"
#include "semmap/runtime/worker.hpp"
#include "semmap/runtime/writer.hpp"

namespace semmap::player {
namespace {


class PlayerNode : public runtime::Component {
 public:
  void configure(const config::Node& params) override { options_ = read_player_options(params); }

  void start(runtime::ComponentContext& context) override {
    context_ = &context;
    source_ = open_scan_source(options_);
    runtime::TopicSpec scans = runtime::topics::kScans;
    scans.qos_profile = options_.qos;
    scan_writer_ = std::make_unique<runtime::Writer<msg::PointCloudPubSubType>>(context.participant, scans);
    if (auto truth = source_->ground_truth()) {
      truth_writer_ =
          std::make_unique<runtime::Writer<msg::TrajectoryPubSubType>>(context.participant, runtime::topics::kGroundTruth);
      truth_writer_->write(runtime::to_msg(*truth, context.robot_id, "map", truth->empty() ? 0 : truth->back().stamp_ns));
    }
    context.logger.info("playing " + std::to_string(source_->size()) + " scans at " + format_number(options_.rate_hz) +
                        " Hz, " + (options_.loops == 0 ? std::string("looping") : std::to_string(options_.loops) + " pass(es)"));
    worker_.start([this] { play(); });
  }

  void stop() override {
    worker_.stop();
    scan_writer_.reset();
    truth_writer_.reset();
  }

  bool done() const override { return done_; }

  std::string progress() const override {
    return "published " + std::to_string(published_) + " scans, skipped " + std::to_string(skipped_);
  }

 private:
  bool wait_for_readers() {
    const auto outcome = worker_.wait_until_ready(
        [this] { return scan_writer_->matched_readers() >= options_.wait_for_readers; },
        std::chrono::duration<double>(options_.wait_timeout_s));
    if (outcome == runtime::Worker::Wait::kTimedOut) {
      report_failure("no " + std::to_string(options_.wait_for_readers) + " reader(s) of semmap/scans within " +
                     format_number(options_.wait_timeout_s) + " s");
    }
    return outcome == runtime::Worker::Wait::kReady;
  }

  void play() {
    if (!wait_for_readers()) return;
    const auto period = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
        std::chrono::duration<double>(1.0 / options_.rate_hz));
    const auto truth = source_->ground_truth();
    const std::int64_t period_ns = static_cast<std::int64_t>(1e9 / options_.rate_hz);
    auto next = std::chrono::steady_clock::now();
    std::uint64_t seq = 0;
    msg::PointCloud message;
    for (int pass = 0; options_.loops == 0 || pass < options_.loops; ++pass) {
      for (std::size_t i = 0; i < source_->size(); ++i, ++seq) {
        if (!worker_.sleep_until(next)) return;
        next += period;
        PointCloud scan;
        try {
          scan = source_->load(i);
        } catch (const std::exception& e) {
          ++skipped_;
          if (options_.on_bad_scan == BadScanPolicy::kStop) {
            report_failure(std::string("stopping at a bad scan: ") + e.what());
            return;
          }
          context_->logger.warn(std::string("skipping a bad scan: ") + e.what());
          continue;
        }
        scan.frame_id = options_.frame_id;
        scan.seq = seq;
        // Stamps follow the ground truth when there is one; later passes continue the clock.
        const std::int64_t pass_offset = static_cast<std::int64_t>(pass) * static_cast<std::int64_t>(source_->size()) * period_ns;
        scan.stamp_ns = (truth ? (*truth)[i].stamp_ns : static_cast<std::int64_t>(i) * period_ns) + pass_offset;
        runtime::to_msg(scan, context_->robot_id, message);
        if (!scan_writer_->write(message)) {
          report_failure("could not publish scan " + source_->name(i) + " (readers did not keep up)");
          return;
        }
        ++published_;
        counters_.samples_out++;
      }
    }
    done_ = true;
  }

  PlayerOptions options_;
  runtime::ComponentContext* context_ = nullptr;
  std::unique_ptr<ScanSource> source_;
  std::unique_ptr<runtime::Writer<msg::PointCloudPubSubType>> scan_writer_;
  std::unique_ptr<runtime::Writer<msg::TrajectoryPubSubType>> truth_writer_;
  runtime::Worker worker_;
  std::atomic<bool> done_{false};
  std::atomic<std::uint64_t> published_{0};
  std::atomic<std::uint64_t> skipped_{0};
};

}  // namespace

void register_player_component(runtime::ComponentRegistry& registry) {
  registry.add("player", "publishes a directory of PCD or KITTI scans (or the synthetic room) on semmap/scans",
               [] { return std::make_unique<PlayerNode>(); });
}

}  // namespace semmap::player
