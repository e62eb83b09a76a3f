// A foreign participant on the launcher's domain (this test process) writes the red-team's samples
// into a real semmap-launch running declutter and a recorder of every robot: a robot id that is a
// path, a 40000 x 1 grid at 100 m, a zero quaternion. Each is dropped and logged once, nothing is
// written outside the recorder's folder, memory stays bounded, and a good grid after them is still
// decluttered and recorded. A second launcher running the same components is refused.
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <thread>

#include <gtest/gtest.h>
#include <semmap/msg/OccupancyGridPubSubTypes.h>

#include "process_harness.hpp"
#include "semmap/runtime/convert.hpp"
#include "semmap/runtime/writer.hpp"

namespace semmap::testing {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

// Peak resident memory of a running process, from /proc (VmHWM), in MiB; -1 when unknown.
long peak_rss_mib(pid_t pid) {
  std::ifstream status("/proc/" + std::to_string(pid) + "/status");
  for (std::string line; std::getline(status, line);) {
    if (line.rfind("VmHWM:", 0) == 0) return std::stol(line.substr(6)) / 1024;
  }
  return -1;
}

msg::OccupancyGrid grid(const std::string& robot, int width, int height, double resolution_m, std::uint64_t version) {
  OccupancyGrid g;
  g.width = width;
  g.height = height;
  g.resolution_m = resolution_m;
  g.cells.assign(static_cast<std::size_t>(width) * static_cast<std::size_t>(height), 0);
  for (int x = 0; x < width; ++x) g.cells[static_cast<std::size_t>(x)] = 100;  // a wall along the bottom row
  msg::OccupancyGrid m;
  runtime::to_msg(g, robot, 1000 + static_cast<std::int64_t>(version), m);
  m.version(version);
  return m;
}

std::string fleet_config(const std::string& dir) {
  return "robots:\n"
         "  - id: fleet\n"
         "    components:\n"
         "      - {type: declutter, params: {period_s: 0}}\n"
         "      - type: recorder\n"
         "        params:\n"
         "          out_dir: " + dir + "/rec\n"
         "          all_robots: true\n"
         "          topics:\n"
         "            - {topic: semmap/occupancy}\n"
         "            - {topic: semmap/decluttered}\n";
}

TEST(HostileDds, ForeignSamplesAreDroppedAndNothingIsWrittenOutsideTheRecordersFolder) {
  const std::string dir = make_temp_dir("hostile_dds");
  write_file(dir + "/fleet.yaml", fleet_config(dir));
  const int domain = unique_domain_id();
  LaunchedProcess launcher({launcher_path(), dir + "/fleet.yaml"}, domain, dir + "/fleet.log");

  runtime::DdsSettings settings;
  settings.domain_id = domain;
  auto participant = std::make_shared<runtime::Participant>(settings, "foreign");
  runtime::Writer<msg::OccupancyGridPubSubType> foreign(participant, runtime::topics::kOccupancy);
  ASSERT_TRUE(foreign.wait_for_readers(2, 20s)) << launcher.log();  // declutter's and the recorder's

  msg::OccupancyGrid traversal = grid("../../../../x", 4, 4, 0.05, 1);
  msg::OccupancyGrid dot_dot = grid("..", 4, 4, 0.05, 2);
  msg::OccupancyGrid wide = grid("fleet", 40000, 1, 100.0, 3);
  msg::OccupancyGrid zero_rotation = grid("fleet", 4, 4, 0.05, 4);
  zero_rotation.origin().orientation().w(0.0);
  for (const msg::OccupancyGrid* bad : {&traversal, &dot_dot, &wide, &zero_rotation}) {
    foreign.write(*bad);
    std::this_thread::sleep_for(200ms);  // map QoS keeps one sample per instance: let each arrive
  }
  foreign.write(grid("fleet", 40, 30, 0.05, 5));

  const std::string decluttered = dir + "/rec/fleet/decluttered.yaml";
  EXPECT_TRUE(eventually([&] { return fs::exists(decluttered); }, 20s)) << launcher.log();
  EXPECT_TRUE(launcher.running()) << launcher.log();
  const long peak_mib = peak_rss_mib(launcher.pid());
  launcher.signal(SIGTERM);
  EXPECT_EQ(launcher.wait(30s), 0) << launcher.log();

  // 40000 x 1 at 100 m padded to a square was 6.3 GB; bounded, the launcher stays near its idle size.
  std::printf("launcher peak RSS: %ld MiB\n", peak_mib);  // docs/performance.md, "Hostile input"
  EXPECT_GT(peak_mib, 0);
  EXPECT_LT(peak_mib, 400) << "peak RSS of the launcher";
  const std::string log = launcher.log();
  EXPECT_NE(log.find("robot_id is not 1 to 64 of A-Z a-z 0-9 _ - ('../../../../x')"), std::string::npos) << log;
  EXPECT_NE(log.find("origin orientation is not a unit quaternion"), std::string::npos) << log;
  EXPECT_NE(log.find("grid v3 not decluttered"), std::string::npos) << log;
  EXPECT_EQ(log.find("FAILED"), std::string::npos) << log;
  // Nothing above or beside the recorder's folder but what the test itself wrote.
  std::set<std::string> top;
  for (const auto& e : fs::directory_iterator(dir)) top.insert(e.path().filename().string());
  EXPECT_EQ(top, (std::set<std::string>{"fleet.yaml", "fleet.log", "rec"}));
  EXPECT_FALSE(fs::exists(fs::path(dir).parent_path() / "x"));
  std::set<std::string> recorded;
  for (const auto& e : fs::directory_iterator(dir + "/rec")) recorded.insert(e.path().filename().string());
  EXPECT_EQ(recorded, (std::set<std::string>{".semmap-recording", "fleet"}));
  fs::remove_all(dir);
}

TEST(HostileDds, ASecondLauncherRunningTheSameComponentIsRefusedNamingTheFirst) {
  const std::string dir = make_temp_dir("claims");
  const std::string config = "robots:\n  - id: robot1\n    components:\n      - {type: declutter, params: {period_s: 0}}\n";
  write_file(dir + "/first.yaml", config);
  write_file(dir + "/second.yaml", config);
  const int domain = unique_domain_id();
  LaunchedProcess first({launcher_path(), dir + "/first.yaml"}, domain, dir + "/first.log");
  ASSERT_TRUE(eventually([&] { return first.log().find("started (declutter)") != std::string::npos; }, 20s)) << first.log();
  LaunchedProcess second({launcher_path(), dir + "/second.yaml"}, domain, dir + "/second.log");
  EXPECT_EQ(second.wait(20s), 1) << second.log();
  // Refused before starting anything when discovery takes less than the launcher's 300 ms claim
  // wait; under load it may start and be stopped when the claim arrives: refused either way.
  const std::string expected = "refusing to run: robot1/declutter is also run by host ";
  EXPECT_NE(second.log().find(expected), std::string::npos) << second.log();
  EXPECT_NE(second.log().find("pid " + std::to_string(first.pid()) + ", config " + dir + "/first.yaml"), std::string::npos)
      << second.log();
  EXPECT_TRUE(eventually([&] { return first.log().find("which started later and refuses to run it") != std::string::npos; }, 10s))
      << first.log();
  EXPECT_TRUE(first.running());
  first.signal(SIGTERM);
  EXPECT_EQ(first.wait(20s), 0) << first.log();
  fs::remove_all(dir);
}

}  // namespace
}  // namespace semmap::testing
