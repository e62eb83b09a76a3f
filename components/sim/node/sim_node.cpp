// The sim component: one simulated robot of a world, publishing like a real one: scans
// (semmap/scans), wheel odometry (semmap/wheel_odometry), people detections (semmap/people) and
// its ground-truth trajectory so far (semmap/ground_truth, map QoS).
#include "sim_node.hpp"

#include <semmap/msg/OdometryPubSubTypes.h>
#include <semmap/msg/PeoplePubSubTypes.h>
#include <semmap/msg/PointCloudPubSubTypes.h>
#include <semmap/msg/TrajectoryPubSubTypes.h>

#include <atomic>
#include <chrono>

#include "semmap/core/format.hpp"
#include "semmap/runtime/convert.hpp"
#include "semmap/runtime/worker.hpp"
#include "semmap/runtime/writer.hpp"
#include "semmap/sim/simulation_config.hpp"

namespace semmap::sim {
namespace {

class SimNode : public runtime::Component {
 public:
  void configure(const config::Node& params) override {
    world_path_ = params.resolve_path(params.required<std::string>("world"));
    world_ = read_world(config::Node::load_file(world_path_));
    options_.first_robot = params.optional("robot_index", 0);
    options_.robots = 1;
    real_time_factor_ = params.optional("real_time_factor", real_time_factor_);
    params.check(require_non_negative("real_time_factor", real_time_factor_));
    qos_ = params.optional<std::string>("qos", qos_);
    if (qos_ != "stream" && qos_ != "lossless") params.fail("qos", "must be stream or lossless (got " + qos_ + ")");
    wait_for_readers_ = params.optional("wait_for_readers", wait_for_readers_);
    params.check(require_non_negative("wait_for_readers", wait_for_readers_));
    if (auto s = params.optional_child("simulation")) read_simulation_options(*s, options_);
    params.check(options_.Validate());
  }

  void start(runtime::ComponentContext& context) override {
    context_ = &context;
    built_ = build_world(world_);
    simulation_ = std::make_unique<Simulation>(built_, options_);
    runtime::TopicSpec scans = runtime::topics::kScans;
    scans.qos_profile = qos_;
    scan_writer_ = std::make_unique<runtime::Writer<msg::PointCloudPubSubType>>(context.participant, scans);
    odometry_writer_ =
        std::make_unique<runtime::Writer<msg::OdometryPubSubType>>(context.participant, runtime::topics::kWheelOdometry);
    people_writer_ =
        std::make_unique<runtime::Writer<msg::PeopleDetectionsPubSubType>>(context.participant, runtime::topics::kPeople);
    truth_writer_ =
        std::make_unique<runtime::Writer<msg::TrajectoryPubSubType>>(context.participant, runtime::topics::kGroundTruth);
    context.logger.info("simulating robot " + std::to_string(options_.first_robot + 1) + " of " + world_.name + ": " +
                        std::to_string(simulation_->step_count()) + " scans at " +
                        format_number(options_.lidar.rate_hz) + " Hz, real-time factor " +
                        format_number(real_time_factor_) + ", " + std::to_string(built_.boxes.size()) + " boxes");
    worker_.start([this] { run(); });
  }

  void stop() override {
    worker_.stop();
    scan_writer_.reset();
    odometry_writer_.reset();
    people_writer_.reset();
    truth_writer_.reset();
  }

  bool done() const override { return done_; }
  std::string progress() const override {
    return "published " + std::to_string(published_) + " of " +
           std::to_string(simulation_ ? simulation_->step_count() : 0) + " scans";
  }

 private:
  void run() {
    const auto outcome = worker_.wait_until_ready(
        [this] { return scan_writer_->matched_readers() >= wait_for_readers_; }, std::chrono::seconds(30));
    if (outcome == runtime::Worker::Wait::kTimedOut) {
      report_failure("no " + std::to_string(wait_for_readers_) + " reader(s) of semmap/scans within 30 s");
    }
    if (outcome != runtime::Worker::Wait::kReady) return;
    const std::string& robot = context_->robot_id;
    const auto period = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
        std::chrono::duration<double>(real_time_factor_ > 0 ? simulation_->period_s() / real_time_factor_ : 0.0));
    auto next = std::chrono::steady_clock::now();
    Trajectory truth;
    msg::PointCloud scan_msg;
    for (std::size_t i = 0; i < simulation_->step_count(); ++i) {
      if (!worker_.sleep_until(next)) return;
      next += period;
      // Stalled (the process stopped, or a slow machine) by over a second: go on at the pace
      // from now instead of publishing the backlog in a burst no reader would keep up with.
      if (std::chrono::steady_clock::now() > next + std::chrono::seconds(1)) next = std::chrono::steady_clock::now();
      const RobotFrame frame = std::move(simulation_->step(i).front());
      runtime::to_msg(frame.scan, robot, scan_msg);
      const msg::Odometry odometry = runtime::to_odometry_msg(robot, frame.stamp_ns, "odom", "sensor", frame.T_odom_sensor,
                                                              Covariance6(Covariance6::Identity() * 1e-4));
      msg::PeopleDetections people;
      people.robot_id(robot);
      people.header().stamp_ns(frame.stamp_ns);
      people.header().frame_id("map");
      for (const Detection& d : frame.detections) {
        msg::PersonDetection p;
        p.x(d.position_m.x());
        p.y(d.position_m.y());
        p.confidence(d.true_positive ? 0.9 : 0.5);
        people.detections().push_back(p);
      }
      if (!scan_writer_->write(scan_msg)) {
        report_failure("could not publish scan " + std::to_string(i) + " (readers did not keep up)");
        return;
      }
      odometry_writer_->write(odometry);
      people_writer_->write(people);
      truth.push_back({frame.stamp_ns, frame.T_map_sensor});
      if (i % 10 == 9 || i + 1 == simulation_->step_count()) {
        truth_writer_->write(runtime::to_msg(truth, robot, "map", frame.stamp_ns));
      }
      ++published_;
      counters_.samples_out++;
    }
    done_ = true;
  }

  std::string world_path_;
  World world_;
  BuiltWorld built_;
  SimulationOptions options_;
  double real_time_factor_ = 1.0;
  std::string qos_ = "stream";
  int wait_for_readers_ = 0;
  runtime::ComponentContext* context_ = nullptr;
  std::unique_ptr<Simulation> simulation_;
  std::unique_ptr<runtime::Writer<msg::PointCloudPubSubType>> scan_writer_;
  std::unique_ptr<runtime::Writer<msg::OdometryPubSubType>> odometry_writer_;
  std::unique_ptr<runtime::Writer<msg::PeopleDetectionsPubSubType>> people_writer_;
  std::unique_ptr<runtime::Writer<msg::TrajectoryPubSubType>> truth_writer_;
  runtime::Worker worker_;
  std::atomic<bool> done_{false};
  std::atomic<std::uint64_t> published_{0};
};

}  // namespace

void register_sim_component(runtime::ComponentRegistry& registry) {
  registry.add("sim", "one simulated robot in a warehouse world: scans, wheel odometry, people detections, ground truth",
               [] { return std::make_unique<SimNode>(); });
}

}  // namespace semmap::sim
