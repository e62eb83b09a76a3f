// Real Fast DDS in one process: a foreign writer's bad samples are dropped, counted and logged once
// per cause, and never reach the callback; good samples after them still do. Two launchers that
// claim one robot id learn of each other, and exactly the later one is told to refuse.
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <thread>

#include <gtest/gtest.h>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/topic/TopicDataType.hpp>
#include <semmap/msg/OccupancyGridPubSubTypes.h>

#include "dds_test_support.hpp"
#include "semmap/runtime/convert.hpp"
#include "semmap/runtime/reader.hpp"
#include "semmap/runtime/robot_claims.hpp"
#include "semmap/runtime/writer.hpp"

namespace semmap::runtime {
namespace {

using testing::isolated_settings;
using testing::wait_until;

msg::OccupancyGrid grid_sample(const std::string& robot, std::uint64_t version) {
  OccupancyGrid grid;
  grid.width = 3;
  grid.height = 2;
  grid.cells.assign(6, 0);
  msg::OccupancyGrid m;
  to_msg(grid, robot, 1, m);
  m.version(version);
  return m;
}

TEST(HostileSamples, BadSamplesAreDroppedAndCountedAndGoodOnesStillArrive) {
  auto participant = std::make_shared<Participant>(isolated_settings(), "hostile_samples_test");
  const TopicSpec spec{"semmap_test/hostile_" + std::to_string(getpid()), "stream"};
  ComponentContext context{"fleet", "declutter", participant, Logger("fleet", "declutter")};
  context.drops = std::make_shared<SampleDrops>(context.logger);
  std::atomic<int> received{0};
  std::atomic<std::uint64_t> last_version{0};
  Reader<msg::OccupancyGridPubSubType> reader(context, spec, [&](const msg::OccupancyGrid& m) {
    ++received;
    last_version = m.version();
  });
  Writer<msg::OccupancyGridPubSubType> foreign(participant, spec);
  ASSERT_TRUE(foreign.wait_for_readers(1, std::chrono::seconds(5)));

  msg::OccupancyGrid traversal = grid_sample("../../../../x", 1);
  msg::OccupancyGrid huge = grid_sample("robot1", 2);
  huge.width(40000);  // 40000 x 1 cells at 100 m, but only 6 cells sent
  huge.height(1);
  huge.resolution_m(100.0);
  msg::OccupancyGrid zero_rotation = grid_sample("robot1", 3);
  zero_rotation.origin().orientation().w(0.0);
  for (const msg::OccupancyGrid* bad : {&traversal, &huge, &zero_rotation, &zero_rotation}) foreign.write(*bad);
  foreign.write(grid_sample("robot1", 4));

  ASSERT_TRUE(wait_until([&] { return received == 1; }, std::chrono::seconds(5)));
  EXPECT_EQ(last_version, 4u);
  ASSERT_TRUE(wait_until([&] { return context.drops->count() == 4; }, std::chrono::seconds(5)));
  EXPECT_NE(context.drops->summary().find("dropped 4 bad sample(s), last: " + spec.name +
                                           ": from 'robot1': origin orientation is not a unit quaternion"),
            std::string::npos)
      << context.drops->summary();
}

// Any bytes under semmap's type name, as a foreign writer may send them.
class RawOccupancyGridType : public eprosima::fastdds::dds::TopicDataType {
 public:
  RawOccupancyGridType() {
    setName("semmap::msg::OccupancyGrid");
    m_typeSize = 1 << 16;
    m_isGetKeyDefined = true;
  }
  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override {
    const auto* bytes = static_cast<const std::vector<std::uint8_t>*>(data);
    std::copy(bytes->begin(), bytes->end(), payload->data);
    payload->length = static_cast<std::uint32_t>(bytes->size());
    return true;
  }
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t*, void*) override { return false; }
  std::function<std::uint32_t()> getSerializedSizeProvider(void* data) override {
    return [data] { return static_cast<std::uint32_t>(static_cast<std::vector<std::uint8_t>*>(data)->size()); };
  }
  void* createData() override { return new std::vector<std::uint8_t>(); }
  void deleteData(void* data) override { delete static_cast<std::vector<std::uint8_t>*>(data); }
  bool getKey(void*, eprosima::fastrtps::rtps::InstanceHandle_t* handle, bool) override {
    *handle = eprosima::fastrtps::rtps::InstanceHandle_t();
    handle->value[0] = 1;
    return true;
  }
};

TEST(HostileSamples, APayloadThatCannotBeDeserializedIsDroppedAndTheReaderLivesOn) {
  auto ours = std::make_shared<Participant>(isolated_settings(), "hostile_ours");
  const TopicSpec spec{"semmap_test/raw_" + std::to_string(getpid()), "stream"};
  std::atomic<int> received{0};
  Reader<msg::OccupancyGridPubSubType> reader(ours, spec, [&](const msg::OccupancyGrid&) { ++received; });

  // A participant of its own: a type registered there cannot be shared with ours.
  auto foreign = std::make_shared<Participant>(isolated_settings(), "hostile_foreign");
  eprosima::fastdds::dds::TypeSupport raw(new RawOccupancyGridType());
  eprosima::fastdds::dds::Topic& topic = foreign->topic(spec.name, raw);
  auto* writer = foreign->publisher().create_datawriter_with_profile(&topic, spec.qos_profile);
  ASSERT_NE(writer, nullptr);
  ASSERT_TRUE(wait_until([&] {
    eprosima::fastdds::dds::PublicationMatchedStatus status;
    writer->get_publication_matched_status(status);
    return status.current_count > 0;
  }, std::chrono::seconds(5)));

  // The fuzzer's finding: encapsulation byte 0xe5 (Fast CDR throws BadParamException), then a
  // payload cut short, then a good grid serialized by the generated code.
  std::vector<std::uint8_t> bad_encapsulation = {0xe5, 0x01, 0x00, 0x00, 7, 0, 0, 0, 'r', 'o', 'b', 'o', 't', '1', 0};
  std::vector<std::uint8_t> truncated = {0x00, 0x01, 0x00, 0x00, 0xff, 0xff, 0xff, 0x7f};
  msg::OccupancyGrid good = grid_sample("robot1", 9);
  msg::OccupancyGridPubSubType generated;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(generated.getSerializedSizeProvider(&good)());
  ASSERT_TRUE(generated.serialize(&good, &payload));
  std::vector<std::uint8_t> good_bytes(payload.data, payload.data + payload.length);
  for (auto* bytes : {&bad_encapsulation, &truncated, &bad_encapsulation, &good_bytes}) {
    ASSERT_TRUE(writer->write(bytes));
  }
  EXPECT_TRUE(wait_until([&] { return received == 1; }, std::chrono::seconds(5)));
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_EQ(received, 1);
  foreign->publisher().delete_datawriter(writer);
}

TEST(RobotClaims, TwoLaunchersRunningOneComponentOfARobotLearnOfEachOtherAndTheLaterRefuses) {
  auto first_participant = std::make_shared<Participant>(isolated_settings(), "claims_first");
  auto second_participant = std::make_shared<Participant>(isolated_settings(), "claims_second");
  Claimant first = Claimant::self("first.yaml");
  Claimant second = Claimant::self("second.yaml");
  second.started_ns = first.started_ns + 1;
  std::mutex mutex;
  std::vector<ClaimConflict> seen_by_first, seen_by_second;
  RobotClaims first_claims(first_participant, {{"robot1", "player"}, {"robot2", "player"}, {"robot3", "odometry"}}, first,
                           [&](const ClaimConflict& c) {
    std::lock_guard<std::mutex> lock(mutex);
    seen_by_first.push_back(c);
  });
  // robot3/recorder beside the first's robot3/odometry: a robot split across launchers, no conflict.
  RobotClaims second_claims(second_participant, {{"robot2", "player"}, {"robot3", "recorder"}}, second,
                            [&](const ClaimConflict& c) {
    std::lock_guard<std::mutex> lock(mutex);
    seen_by_second.push_back(c);
  });
  ASSERT_TRUE(wait_until([&] {
    std::lock_guard<std::mutex> lock(mutex);
    return !seen_by_first.empty() && !seen_by_second.empty();
  }, std::chrono::seconds(5)));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));  // nothing more may come
  std::lock_guard<std::mutex> lock(mutex);
  ASSERT_EQ(seen_by_first.size(), 1u);  // robot2/player only
  ASSERT_EQ(seen_by_second.size(), 1u);
  EXPECT_EQ(seen_by_first[0].component.full_name(), "robot2/player");
  EXPECT_FALSE(seen_by_first[0].we_started_later);
  EXPECT_EQ(seen_by_first[0].other.config, "second.yaml");
  EXPECT_TRUE(seen_by_second[0].we_started_later);
  EXPECT_EQ(seen_by_second[0].other.describe(), first.describe());
}

}  // namespace
}  // namespace semmap::runtime
