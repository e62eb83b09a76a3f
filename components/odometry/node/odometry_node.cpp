// The odometry component: lidar odometry of one robot. In: semmap/scans (and, with
// use_wheel_odometry, semmap/wheel_odometry as the motion prior). Out: semmap/odometry at scan rate
// and semmap/keyframes (lossless) for the pose graph. Scans are registered on the component's own
// thread; when it falls behind, the oldest queued scans are dropped and counted.
#include "odometry_node.hpp"

#include <semmap/msg/KeyframePubSubTypes.h>
#include <semmap/msg/OdometryPubSubTypes.h>
#include <semmap/msg/PointCloudPubSubTypes.h>

#include <atomic>
#include <deque>
#include <thread>
#include <map>
#include <mutex>

#include "semmap/core/format.hpp"
#include "semmap/odometry/odometry_params.hpp"
#include "semmap/runtime/convert.hpp"
#include "semmap/runtime/reader.hpp"
#include "semmap/runtime/work_queue.hpp"
#include "semmap/runtime/worker.hpp"
#include "semmap/runtime/writer.hpp"

namespace semmap::odometry {
namespace {

class OdometryNode : public runtime::Component {
 public:
  void configure(const config::Node& params) override {
    read_odometry_options(params, options_);
    use_wheel_odometry_ = params.optional("use_wheel_odometry", use_wheel_odometry_);
    queue_capacity_ = params.optional("queue_capacity", queue_capacity_);
    params.check(require_in_range("queue_capacity", queue_capacity_, 1, 100000));
    wait_for_keyframe_readers_ = params.optional("wait_for_keyframe_readers", wait_for_keyframe_readers_);
    params.check(require_in_range("wait_for_keyframe_readers", wait_for_keyframe_readers_, 0, 1000));
    wheel_wait_ms_ = params.optional("wheel_wait_ms", wheel_wait_ms_);
    params.check(require_in_range("wheel_wait_ms", wheel_wait_ms_, 0, 10000));
  }

  void start(runtime::ComponentContext& context) override {
    context_ = &context;
    odometry_ = std::make_unique<LidarOdometry>(options_);
    scans_ = std::make_unique<runtime::WorkQueue<PointCloud>>(static_cast<std::size_t>(queue_capacity_));
    odometry_writer_ =
        std::make_unique<runtime::Writer<msg::OdometryPubSubType>>(context.participant, runtime::topics::kLidarOdometry);
    keyframe_writer_ =
        std::make_unique<runtime::Writer<msg::KeyframePubSubType>>(context.participant, runtime::topics::kKeyframes);
    const auto on_error = [this](const std::string& why) { report_failure(why); };
    if (use_wheel_odometry_) {
      wheel_reader_ = std::make_unique<runtime::Reader<msg::OdometryPubSubType>>(
          context, runtime::topics::kWheelOdometry,
          [this](const msg::Odometry& m) {
            {
              std::lock_guard<std::mutex> lock(wheel_mutex_);
              wheel_[m.header().stamp_ns()] = runtime::from_msg(m.pose());
              while (wheel_.size() > 200) wheel_.erase(wheel_.begin());
            }
            wheel_arrived_.notify_all();
          },
          context.robot_id, on_error);
    }
    scan_reader_ = std::make_unique<runtime::Reader<msg::PointCloudPubSubType>>(
        context, runtime::topics::kScans,
        [this](const msg::PointCloud& m) {
          scans_->push(runtime::from_msg(m));
          counters_.samples_in++;
        },
        context.robot_id, on_error);
    context.logger.info("lidar odometry: resolutions " + std::to_string(options_.scan_registration().resolutions_m.size()) +
                        " levels, keyframe every " + format_number(options_.keyframe_translation_m) + " m / " +
                        format_number(options_.keyframe_rotation_rad * 180.0 / M_PI) + " deg, prior " +
                        (use_wheel_odometry_ ? "wheel odometry" : "constant velocity"));
    worker_.start([this] { run(); });
  }

  void stop() override {
    scan_reader_.reset();
    wheel_reader_.reset();
    if (scans_) scans_->close();  // the worker drains what is queued, then ends
    wheel_arrived_.notify_all();
    worker_.stop();
    odometry_writer_.reset();
    keyframe_writer_.reset();
  }

  std::string progress() const override {
    return std::to_string(processed_) + " scans, " + std::to_string(keyframes_) + " keyframes, " +
           std::to_string(scans_ ? scans_->dropped() : 0) + " dropped, last " + format_number(last_ms_) + " ms";
  }

 private:
  // The wheel pose with this stamp, waiting a little for it (it may arrive just after the scan).
  std::optional<Eigen::Isometry3d> wheel_pose_at(std::int64_t stamp_ns) {
    if (!use_wheel_odometry_) return std::nullopt;
    std::unique_lock<std::mutex> lock(wheel_mutex_);
    wheel_arrived_.wait_for(lock, std::chrono::milliseconds(wheel_wait_ms_),
                            [&] { return wheel_.count(stamp_ns) > 0 || (!wheel_.empty() && wheel_.rbegin()->first > stamp_ns); });
    const auto it = wheel_.find(stamp_ns);
    if (it == wheel_.end()) return std::nullopt;
    return it->second;
  }

  void run() {
    const std::string& robot = context_->robot_id;
    while (auto scan = scans_->pop()) {
      const OdometryStep step = odometry_->process(*scan, wheel_pose_at(scan->stamp_ns));
      last_ms_ = step.time_ms;
      ++processed_;
      // A scan that could not be registered has infinite covariance; DDS readers get a finite
      // "unknown" (1 m, 1 rad) rather than inf.
      const Covariance6 covariance = step.covariance.allFinite() ? step.covariance : Covariance6(Covariance6::Identity());
      odometry_writer_->write(runtime::to_odometry_msg(robot, step.stamp_ns, "odom", "sensor", step.T_odom_sensor, covariance));
      counters_.samples_out++;
      if (!step.registered && processed_ > 1 && !step.keyframe) {
        context_->logger.warn("scan " + std::to_string(scan->seq) + " not registered (" + step.message +
                              "); kept the motion prediction");
      }
      if (step.keyframe) pending_.push_back(std::move(*step.keyframe));
      if (!publish_pending_keyframes()) return;
    }
    // The scans have ended: give a late pose graph a last chance to match before giving up.
    if (!pending_.empty()) {
      const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(2);  // within the launcher's 5 s stop
      while (!pending_.empty() && std::chrono::steady_clock::now() < deadline) {
        if (!publish_pending_keyframes()) return;
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      }
      if (!pending_.empty()) {
        context_->logger.warn(std::to_string(pending_.size()) + " keyframe(s) never published: fewer than " +
                              std::to_string(wait_for_keyframe_readers_) + " keyframe reader(s) matched");
      }
    }
  }

  // Keyframes are held until wait_for_keyframe_readers readers have matched (keyframes are not
  // kept for late joiners), then published in order. False after a failed write.
  bool publish_pending_keyframes() {
    if (keyframe_writer_->matched_readers() < wait_for_keyframe_readers_) return true;
    msg::Keyframe keyframe_msg;
    while (!pending_.empty()) {
      runtime::to_msg(pending_.front(), context_->robot_id, keyframe_msg);
      if (!keyframe_writer_->write(keyframe_msg)) {
        report_failure("could not publish keyframe " + std::to_string(pending_.front().id) + " (pose graph not keeping up)");
        return false;
      }
      pending_.pop_front();
      ++keyframes_;
      counters_.samples_out++;
    }
    return true;
  }

  LidarOdometryOptions options_;
  bool use_wheel_odometry_ = true;
  int queue_capacity_ = 20;
  int wheel_wait_ms_ = 50;
  int wait_for_keyframe_readers_ = 0;
  std::deque<Keyframe> pending_;  // worker thread only
  runtime::ComponentContext* context_ = nullptr;
  std::unique_ptr<LidarOdometry> odometry_;
  std::unique_ptr<runtime::WorkQueue<PointCloud>> scans_;
  std::unique_ptr<runtime::Reader<msg::PointCloudPubSubType>> scan_reader_;
  std::unique_ptr<runtime::Reader<msg::OdometryPubSubType>> wheel_reader_;
  std::unique_ptr<runtime::Writer<msg::OdometryPubSubType>> odometry_writer_;
  std::unique_ptr<runtime::Writer<msg::KeyframePubSubType>> keyframe_writer_;
  std::mutex wheel_mutex_;
  std::condition_variable wheel_arrived_;
  std::map<std::int64_t, Eigen::Isometry3d> wheel_;
  runtime::Worker worker_;
  std::atomic<std::uint64_t> processed_{0};
  std::atomic<std::uint64_t> keyframes_{0};
  std::atomic<double> last_ms_{0.0};
};

}  // namespace

void register_odometry_component(runtime::ComponentRegistry& registry) {
  registry.add("odometry", "lidar odometry: scan-to-local-map D2D-NDT with a soft motion prior; odometry and keyframes",
               [] { return std::make_unique<OdometryNode>(); });
}

}  // namespace semmap::odometry
