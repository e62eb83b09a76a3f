// Bytes on the wire per robot: subscribes on $SEMMAP_DOMAIN_ID to what a robot sends the fleet
// (semmap/keyframes, semmap/poses, semmap/map_cloud, semmap/people) and sums each sample's
// serialized size (CDR, as Fast DDS puts it in the RTPS DATA: encapsulation included, RTPS and
// UDP headers not), per robot and topic. Rates are per second of the robot's own clock (its
// stamps), so a simulation faster than real time gives the rate of a robot at real time.
//   fleet_wire_bench [--seconds S]   (listens S s, or until SIGINT; then prints a markdown table)
#include <CLI/CLI.hpp>

#include <semmap/msg/KeyframePubSubTypes.h>
#include <semmap/msg/PeoplePubSubTypes.h>
#include <semmap/msg/PointCloudPubSubTypes.h>
#include <semmap/msg/TrajectoryPubSubTypes.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <limits>
#include <map>
#include <mutex>
#include <thread>

#include "semmap/runtime/dds_settings.hpp"
#include "semmap/runtime/participant.hpp"
#include "semmap/runtime/reader.hpp"

namespace {

std::atomic<bool> interrupted{false};

struct Tally {
  std::uint64_t samples = 0;
  std::uint64_t bytes = 0;
};
struct RobotClock {
  std::int64_t first_ns = std::numeric_limits<std::int64_t>::max();
  std::int64_t last_ns = std::numeric_limits<std::int64_t>::min();
};

class Counter {
 public:
  template <class PubSubType>
  void count(const std::string& topic, const typename PubSubType::type& m) {
    PubSubType type;
    const std::uint32_t size = type.getSerializedSizeProvider(const_cast<typename PubSubType::type*>(&m))();
    std::lock_guard<std::mutex> lock(mutex_);
    Tally& t = tallies_[m.robot_id()][topic];
    t.samples++;
    t.bytes += size;
    RobotClock& c = clocks_[m.robot_id()];
    c.first_ns = std::min(c.first_ns, m.header().stamp_ns());
    c.last_ns = std::max(c.last_ns, m.header().stamp_ns());
  }

  void print() const {
    std::lock_guard<std::mutex> lock(mutex_);
    std::printf("| robot | topic | samples | bytes | robot time s | bytes/s |\n|---|---|---:|---:|---:|---:|\n");
    for (const auto& [robot, topics] : tallies_) {
      const RobotClock& c = clocks_.at(robot);
      const double span_s = static_cast<double>(c.last_ns - c.first_ns) * 1e-9;
      std::uint64_t total = 0;
      for (const auto& [topic, t] : topics) {
        total += t.bytes;
        std::printf("| %s | %s | %llu | %llu | %.1f | %.0f |\n", robot.c_str(), topic.c_str(),
                    static_cast<unsigned long long>(t.samples), static_cast<unsigned long long>(t.bytes), span_s,
                    span_s > 0 ? static_cast<double>(t.bytes) / span_s : 0.0);
      }
      std::printf("| %s | all | | %llu | %.1f | %.0f |\n", robot.c_str(), static_cast<unsigned long long>(total), span_s,
                  span_s > 0 ? static_cast<double>(total) / span_s : 0.0);
    }
  }

 private:
  mutable std::mutex mutex_;
  std::map<std::string, std::map<std::string, Tally>> tallies_;
  std::map<std::string, RobotClock> clocks_;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"fleet_wire_bench: serialized bytes per robot and topic on the fleet's input topics"};
  double seconds = 0;
  app.add_option("--seconds", seconds, "listen this long (0: until SIGINT)");
  CLI11_PARSE(app, argc, argv);
  std::signal(SIGINT, [](int) { interrupted = true; });
  std::signal(SIGTERM, [](int) { interrupted = true; });

  namespace rt = semmap::runtime;
  rt::DdsSettings settings;
  settings.domain_id = rt::effective_domain_id(settings);
  auto participant = std::make_shared<rt::Participant>(settings, "fleet_wire_bench");
  Counter counter;
  using semmap::msg::KeyframePubSubType;
  using semmap::msg::PeopleDetectionsPubSubType;
  using semmap::msg::PointCloudPubSubType;
  using semmap::msg::TrajectoryPubSubType;
  rt::Reader<KeyframePubSubType> keyframes(participant, rt::topics::kKeyframes, [&](const semmap::msg::Keyframe& m) {
    counter.count<KeyframePubSubType>("semmap/keyframes", m);
  });
  rt::Reader<TrajectoryPubSubType> poses(participant, rt::topics::kPoses, [&](const semmap::msg::Trajectory& m) {
    counter.count<TrajectoryPubSubType>("semmap/poses", m);
  });
  rt::Reader<PointCloudPubSubType> map(participant, rt::topics::kMapCloud, [&](const semmap::msg::PointCloud& m) {
    counter.count<PointCloudPubSubType>("semmap/map_cloud", m);
  });
  rt::Reader<PeopleDetectionsPubSubType> people(participant, rt::topics::kPeople,
                                                [&](const semmap::msg::PeopleDetections& m) {
                                                  counter.count<PeopleDetectionsPubSubType>("semmap/people", m);
                                                });
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (!interrupted && (seconds <= 0 || std::chrono::steady_clock::now() < deadline)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  counter.print();
  return 0;
}
