// Real Fast DDS in one process: typed writers and readers over the default (local) profile.
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <map>
#include <mutex>
#include <thread>

#include <gtest/gtest.h>
#include <semmap/msg/StatusPubSubTypes.h>
#include <semmap/msg/TrajectoryPubSubTypes.h>

#include "dds_test_support.hpp"
#include "semmap/runtime/convert.hpp"
#include "semmap/runtime/reader.hpp"
#include "semmap/runtime/writer.hpp"

namespace semmap::runtime {
namespace {

using testing::isolated_settings;
using testing::wait_until;

msg::Trajectory trajectory_of(const std::string& robot, int poses) {
  Trajectory t;
  for (int i = 0; i < poses; ++i) t.push_back({i, Eigen::Isometry3d(Eigen::Translation3d(i, 0, 0))});
  return to_msg(t, robot, "map", poses);
}

TEST(PubSub, LateJoinerGetsTheLastSampleOfEveryRobot) {
  auto participant = std::make_shared<Participant>(isolated_settings(), "pubsub_test");
  const TopicSpec spec{"semmap_test/latched_" + std::to_string(getpid()), "map"};
  Writer<msg::TrajectoryPubSubType> writer(participant, spec);
  for (int n = 1; n <= 3; ++n) writer.write(trajectory_of("robot_a", n));
  writer.write(trajectory_of("robot_b", 7));

  std::mutex mutex;
  std::map<std::string, std::vector<std::size_t>> received;
  Reader<msg::TrajectoryPubSubType> reader(participant, spec, [&](const msg::Trajectory& m) {
    std::lock_guard<std::mutex> lock(mutex);
    received[m.robot_id()].push_back(m.poses().size());
  });
  ASSERT_TRUE(wait_until([&] {
    std::lock_guard<std::mutex> lock(mutex);
    return received.size() == 2;
  }, std::chrono::seconds(10)));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  std::lock_guard<std::mutex> lock(mutex);
  // KEEP_LAST 1 per instance: only the newest sample of each robot, never the older ones.
  EXPECT_EQ(received["robot_a"], (std::vector<std::size_t>{3}));
  EXPECT_EQ(received["robot_b"], (std::vector<std::size_t>{7}));
}

TEST(PubSub, RobotFilterDropsOtherRobots) {
  auto participant = std::make_shared<Participant>(isolated_settings(), "pubsub_filter_test");
  const TopicSpec spec{"semmap_test/filtered_" + std::to_string(getpid()), "lossless"};
  std::atomic<int> mine{0}, others{0};
  Reader<msg::TrajectoryPubSubType> reader(
      participant, spec,
      [&](const msg::Trajectory& m) { (m.robot_id() == "me" ? mine : others)++; }, std::string("me"));
  Writer<msg::TrajectoryPubSubType> writer(participant, spec);
  ASSERT_TRUE(writer.wait_for_readers(1, std::chrono::seconds(10)));
  for (int i = 0; i < 5; ++i) {
    writer.write(trajectory_of("me", 1));
    writer.write(trajectory_of("someone_else", 1));
  }
  ASSERT_TRUE(writer.wait_for_acknowledgments(std::chrono::seconds(10)));
  EXPECT_TRUE(wait_until([&] { return mine == 5; }, std::chrono::seconds(5)));
  EXPECT_EQ(others, 0);
}

TEST(PubSub, TopicWithAnotherTypeIsRefused) {
  auto participant = std::make_shared<Participant>(isolated_settings(), "pubsub_type_test");
  const TopicSpec spec{"semmap_test/typed_" + std::to_string(getpid()), "stream"};
  Writer<msg::TrajectoryPubSubType> writer(participant, spec);
  EXPECT_THROW((Writer<msg::StatusPubSubType>(participant, spec)), DdsError);
}

}  // namespace
}  // namespace semmap::runtime
