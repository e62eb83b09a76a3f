// System tests: real semmap-launch processes talking real Fast DDS on a domain of their own.
#include <signal.h>

#include <filesystem>
#include <regex>
#include <sstream>

#include <gtest/gtest.h>

#include "process_harness.hpp"
#include "semmap/core/checksum.hpp"
#include "semmap/core/pcd.hpp"
#include "semmap/core/synthetic_scans.hpp"
#include "semmap/core/tum.hpp"
#include "semmap/sim/simulation.hpp"

namespace semmap::testing {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

// Writes the synthetic room's scans as PCDs and ground truth as TUM; returns the sequence.
SyntheticSequence write_scan_directory(const std::string& dir, int count, int points_per_ring = 300) {
  SyntheticScanOptions options;
  options.scan_count = count;
  options.points_per_ring = points_per_ring;
  SyntheticSequence sequence = make_synthetic_sequence(options);
  fs::create_directories(dir);
  for (int i = 0; i < count; ++i) {
    char name[32];
    std::snprintf(name, sizeof(name), "/%06d.pcd", i);
    write_pcd(dir + name, sequence.scans[static_cast<std::size_t>(i)]);
  }
  write_tum(dir + "/ground_truth.tum", sequence.T_map_sensor);
  return sequence;
}

std::uint32_t crc_of(const PointCloud& cloud) {
  return crc32(cloud.points.data(), cloud.points.size() * sizeof(Eigen::Vector3f));
}

struct IndexRow {
  std::uint64_t seq;
  std::int64_t stamp_ns;
  std::size_t points;
  std::uint32_t crc;
};

std::vector<IndexRow> index_rows(const std::string& path) {
  std::vector<IndexRow> rows;
  for (const std::string& line : csv_rows(path)) {
    IndexRow row{};
    char comma;
    std::istringstream in(line);
    in >> row.seq >> comma >> row.stamp_ns >> comma >> row.points >> comma >> row.crc;
    rows.push_back(row);
  }
  return rows;
}

std::string player_config(const std::string& scans_dir, const std::string& extra_params, const std::string& launch) {
  return (launch.empty() ? "" : "launch:\n" + launch) +
         "robots:\n"
         "  - id: robot1\n"
         "    components:\n"
         "      - name: player\n"
         "        type: player\n"
         "        params:\n"
         "          source: pcd_directory\n"
         "          path: " + scans_dir + "\n" + extra_params;
}

std::string recorder_config(const std::string& out_dir, const std::string& topics) {
  return "robots:\n"
         "  - id: robot1\n"
         "    components:\n"
         "      - name: recorder\n"
         "        type: recorder\n"
         "        params:\n"
         "          out_dir: " + out_dir + "\n"
         "          topics:\n" + topics;
}

TEST(System, PlayerToRecorderAcrossTwoProcesses) {
  const std::string dir = make_temp_dir("p2r");
  const SyntheticSequence sequence = write_scan_directory(dir + "/scans", 12);
  write_file(dir + "/player.yaml",
             player_config(dir + "/scans",
                           "          ground_truth_tum: " + dir + "/scans/ground_truth.tum\n"
                           "          rate_hz: 20\n          qos: lossless\n          wait_for_readers: 1\n",
                           "  run_until_done: [robot1/player]\n  linger_s: 0.5\n"));
  write_file(dir + "/recorder.yaml", recorder_config(dir + "/out", "            - {topic: semmap/scans, qos: lossless}\n"
                                                                   "            - {topic: semmap/ground_truth}\n"));
  const int domain = unique_domain_id();
  LaunchedProcess recorder({launcher_path(), dir + "/recorder.yaml"}, domain, dir + "/recorder.log");
  LaunchedProcess player({launcher_path(), dir + "/player.yaml"}, domain, dir + "/player.log");

  EXPECT_EQ(player.wait(60s), 0) << player.log();
  const std::string index = dir + "/out/robot1/scans/index.csv";
  ASSERT_TRUE(eventually([&] { return csv_rows(index).size() == 12; }, 20s)) << recorder.log();
  ASSERT_TRUE(eventually([&] { return fs::exists(dir + "/out/robot1/ground_truth.tum"); }, 10s));
  recorder.signal(SIGTERM);
  EXPECT_EQ(recorder.wait(20s), 0) << recorder.log();

  const std::vector<IndexRow> rows = index_rows(index);
  ASSERT_EQ(rows.size(), 12u);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    EXPECT_EQ(rows[i].seq, i);
    EXPECT_EQ(rows[i].stamp_ns, sequence.T_map_sensor[i].stamp_ns);
    char name[32];
    std::snprintf(name, sizeof(name), "/%06zu.pcd", i);
    const PointCloud received = read_pcd(dir + "/out/robot1/scans" + name);
    EXPECT_EQ(received.points, sequence.scans[i].points) << "scan " << i;
    EXPECT_EQ(received.intensity, sequence.scans[i].intensity) << "scan " << i;
  }
  const Trajectory truth = read_tum(dir + "/out/robot1/ground_truth.tum");
  ASSERT_EQ(truth.size(), sequence.T_map_sensor.size());
  for (std::size_t i = 0; i < truth.size(); ++i) {
    EXPECT_EQ(truth[i].stamp_ns, sequence.T_map_sensor[i].stamp_ns);
    EXPECT_TRUE(truth[i].T_frame_body.isApprox(sequence.T_map_sensor[i].T_frame_body, 1e-9));
  }
  fs::remove_all(dir);
}

TEST(System, ThousandOneMebibyteCloudsArriveCompleteAndInOrder) {
  const std::string dir = make_temp_dir("mib");
  // 10 distinct clouds of 87,382 points: 1,048,584 bytes of xyz each (>= 1 MiB), played 100 times.
  fs::create_directories(dir + "/scans");
  std::vector<std::uint32_t> crcs;
  for (int k = 0; k < 10; ++k) {
    PointCloud cloud;
    cloud.points.resize(87382);
    for (std::size_t i = 0; i < cloud.points.size(); ++i) {
      cloud.points[i] = Eigen::Vector3f(static_cast<float>(i) * 1e-3f, static_cast<float>(k), static_cast<float>(i % 97));
    }
    crcs.push_back(crc_of(cloud));
    write_pcd(dir + "/scans/" + std::to_string(k) + ".pcd", cloud);
  }
  write_file(dir + "/player.yaml",
             player_config(dir + "/scans", "          rate_hz: 1000\n          loops: 100\n          qos: lossless\n"
                                           "          wait_for_readers: 1\n",
                           "  run_until_done: [robot1/player]\n  linger_s: 0.5\n"));
  write_file(dir + "/recorder.yaml",
             recorder_config(dir + "/out", "            - {topic: semmap/scans, qos: lossless, write_clouds: false}\n"));
  const int domain = unique_domain_id();
  LaunchedProcess recorder({launcher_path(), dir + "/recorder.yaml"}, domain, dir + "/recorder.log");
  LaunchedProcess player({launcher_path(), dir + "/player.yaml"}, domain, dir + "/player.log");
  const auto start = std::chrono::steady_clock::now();
  EXPECT_EQ(player.wait(120s), 0) << player.log();
  const std::string index = dir + "/out/robot1/scans/index.csv";
  ASSERT_TRUE(eventually([&] { return csv_rows(index).size() >= 1000; }, 30s)) << recorder.log();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  recorder.signal(SIGTERM);
  EXPECT_EQ(recorder.wait(20s), 0) << recorder.log();

  const std::vector<IndexRow> rows = index_rows(index);
  ASSERT_EQ(rows.size(), 1000u);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    ASSERT_EQ(rows[i].seq, i) << "out of order or missing at " << i;
    ASSERT_EQ(rows[i].points, 87382u);
    ASSERT_EQ(rows[i].crc, crcs[i % 10]) << "cloud " << i << " altered";
  }
  std::printf("1000 clouds of 1 MiB across two processes in %.2f s (%.0f MiB/s, start-up included)\n", seconds,
              1000 * 1.0000076 / seconds);
  fs::remove_all(dir);
}

TEST(System, LateJoiningReaderGetsTheLastTransientLocalSample) {
  const std::string dir = make_temp_dir("late");
  const SyntheticSequence sequence = write_scan_directory(dir + "/scans", 5);
  write_file(dir + "/player.yaml",
             player_config(dir + "/scans", "          ground_truth_tum: " + dir + "/scans/ground_truth.tum\n"
                                           "          rate_hz: 50\n", ""));
  write_file(dir + "/recorder.yaml", recorder_config(dir + "/out", "            - {topic: semmap/ground_truth}\n"));
  const int domain = unique_domain_id();
  LaunchedProcess player({launcher_path(), dir + "/player.yaml"}, domain, dir + "/player.log");
  ASSERT_TRUE(eventually([&] { return player.log().find("robot1/player: done") != std::string::npos; }, 30s))
      << player.log();
  // The player has published its ground truth and finished before the reader exists.
  LaunchedProcess recorder({launcher_path(), dir + "/recorder.yaml"}, domain, dir + "/recorder.log");
  const std::string tum = dir + "/out/robot1/ground_truth.tum";
  ASSERT_TRUE(eventually([&] { return fs::exists(tum) && read_tum(tum).size() == 5; }, 20s)) << recorder.log();
  const Trajectory truth = read_tum(tum);
  for (std::size_t i = 0; i < truth.size(); ++i) EXPECT_EQ(truth[i].stamp_ns, sequence.T_map_sensor[i].stamp_ns);
  recorder.signal(SIGTERM);
  player.signal(SIGINT);
  EXPECT_EQ(recorder.wait(20s), 0);
  EXPECT_EQ(player.wait(20s), 0) << player.log();
  fs::remove_all(dir);
}

TEST(System, KilledComponentProcessIsRestartedAndTheFlowResumes) {
  const std::string dir = make_temp_dir("kill");
  write_scan_directory(dir + "/scans", 5);
  write_file(dir + "/launch.yaml",
             "launch:\n  restart: {max_restarts: 3, backoff_initial_s: 0.2}\n"
             "robots:\n"
             "  - id: robot1\n"
             "    components:\n"
             "      - name: player\n"
             "        type: player\n"
             "        process: own\n"
             "        params: {source: pcd_directory, path: " + dir + "/scans, rate_hz: 25, loops: 0, wait_for_readers: 1}\n"
             "      - name: recorder\n"
             "        type: recorder\n"
             "        params:\n"
             "          out_dir: " + dir + "/out\n"
             "          topics: [{topic: semmap/scans, write_clouds: false}, {topic: semmap/status}]\n");
  LaunchedProcess launcher({launcher_path(), dir + "/launch.yaml"}, unique_domain_id(), dir + "/launch.log");
  const std::string index = dir + "/out/robot1/scans/index.csv";
  ASSERT_TRUE(eventually([&] { return csv_rows(index).size() >= 10; }, 30s)) << launcher.log();

  std::smatch match;
  const std::string log = launcher.log();
  ASSERT_TRUE(std::regex_search(log, match, std::regex(R"(robot1/player: process started \(pid (\d+)\))"))) << log;
  const pid_t child = std::stoi(match[1]);
  ASSERT_EQ(kill(child, SIGKILL), 0);
  ASSERT_TRUE(eventually([&] { return launcher.log().find("robot1/player: process restarted") != std::string::npos; }, 20s))
      << launcher.log();
  EXPECT_NE(launcher.log().find("killed by SIGKILL; restarting"), std::string::npos) << launcher.log();

  // The new process waits for the recorder and plays from its first scan: seq restarts at 0.
  const std::size_t before = csv_rows(index).size();
  ASSERT_TRUE(eventually([&] { return csv_rows(index).size() >= before + 10; }, 30s)) << launcher.log();
  const std::vector<IndexRow> rows = index_rows(index);
  bool restarted_from_zero = false;
  for (std::size_t i = 1; i < rows.size(); ++i) restarted_from_zero |= rows[i].seq == 0 && rows[i - 1].seq > 0;
  EXPECT_TRUE(restarted_from_zero);

  // Heartbeats of both components, the player's from its own process, arrive on semmap/status.
  // They come once a second: on a loaded machine the first player process can be killed before
  // its first one, so wait for them rather than read once.
  const std::string status_csv = dir + "/out/status.csv";
  const auto has_heartbeat = [&](const char* row) {
    return fs::exists(status_csv) && read_file(status_csv).find(row) != std::string::npos;
  };
  EXPECT_TRUE(eventually([&] { return has_heartbeat(",robot1,player,player,1,"); }, 15s)) << read_file(status_csv);
  EXPECT_TRUE(eventually([&] { return has_heartbeat(",robot1,recorder,recorder,1,"); }, 15s)) << read_file(status_csv);

  std::smatch restarted;
  const std::string after = launcher.log();
  ASSERT_TRUE(std::regex_search(after, restarted, std::regex(R"(robot1/player: process restarted \(pid (\d+))")));
  const pid_t new_child = std::stoi(restarted[1]);
  launcher.signal(SIGTERM);
  EXPECT_EQ(launcher.wait(20s), 0) << launcher.log();
  EXPECT_NE(launcher.log().find("robot1/recorder: stopped"), std::string::npos);
  EXPECT_EQ(kill(new_child, 0), -1) << "the restarted player outlived the launcher";
  fs::remove_all(dir);
}

TEST(System, AProcessThatKeepsDyingFailsForGoodAfterItsRestarts) {
  const std::string dir = make_temp_dir("restarts");
  // Nobody reads semmap/scans, so this player fails 0.2 s after every start.
  write_file(dir + "/launch.yaml",
             "launch:\n  restart: {max_restarts: 2, backoff_initial_s: 0.1, backoff_max_s: 0.4}\n"
             "robots:\n"
             "  - id: robot1\n"
             "    components:\n"
             "      - {type: player, process: own, params: {wait_for_readers: 1, wait_timeout_s: 0.2}}\n");
  LaunchedProcess launcher({launcher_path(), dir + "/launch.yaml"}, unique_domain_id(), dir + "/launch.log");
  EXPECT_EQ(launcher.wait(60s), 1) << launcher.log();
  const std::string log = launcher.log();
  EXPECT_NE(log.find("ERROR robot1/player: failed: no 1 reader(s) of semmap/scans within 0.2 s"), std::string::npos) << log;
  EXPECT_NE(log.find("exited with code 1; restarting in 0.1 s (restart 1 of at most 2)"), std::string::npos) << log;
  EXPECT_NE(log.find("exited with code 1; restarting in 0.2 s (restart 2 of at most 2)"), std::string::npos) << log;
  EXPECT_NE(log.find("exited with code 1; restarted 2 time(s) already: failed for good"), std::string::npos) << log;
  EXPECT_NE(log.find("summary: robot1/player FAILED for good, 2 restart(s)"), std::string::npos) << log;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace semmap::testing

namespace semmap::testing {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

TEST(System, SimulatorPublishesScansOdometryAndPeopleThatTheRecorderWrites) {
  const std::string dir = make_temp_dir("sim");
  const std::string world = std::string(SEMMAP_SOURCE_DIR) + "/config/worlds/two_halls.yaml";
  write_file(dir + "/launch.yaml",
             "launch: {run_until_done: [robot1/sim], linger_s: 0.5}\n"
             "robots:\n"
             "  - id: robot1\n"
             "    components:\n"
             "      - type: sim\n"
             "        process: own\n"
             "        params:\n"
             "          world: " + world + "\n"
             "          real_time_factor: 0\n"
             "          qos: lossless\n"
             "          wait_for_readers: 1\n"
             "          simulation: {duration_s: 1.5, lidar: {azimuth_step_deg: 1.0}}\n"
             "      - type: recorder\n"
             "        params:\n"
             "          out_dir: " + dir + "/out\n"
             "          topics: [{topic: semmap/scans, qos: lossless, write_clouds: false}, {topic: semmap/wheel_odometry},\n"
             "                   {topic: semmap/people}, {topic: semmap/ground_truth}]\n");
  LaunchedProcess launcher({launcher_path(), dir + "/launch.yaml"}, unique_domain_id(), dir + "/launch.log");
  ASSERT_EQ(launcher.wait(90s), 0) << launcher.log();

  // The same simulation in this process: every recorded scan must be the one it computes.
  const sim::BuiltWorld built = sim::build_world(sim::read_world(world));
  sim::SimulationOptions options;
  options.duration_s = 1.5;
  options.lidar.azimuth_step_deg = 1.0;
  sim::Simulation simulation(built, options);
  const std::vector<IndexRow> rows = index_rows(dir + "/out/robot1/scans/index.csv");
  ASSERT_EQ(rows.size(), simulation.step_count());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const sim::RobotFrame frame = simulation.step(i).front();
    EXPECT_EQ(rows[i].seq, i);
    EXPECT_EQ(rows[i].stamp_ns, frame.stamp_ns);
    EXPECT_EQ(rows[i].crc, crc_of(frame.scan)) << "scan " << i;
  }
  const Trajectory odometry = read_tum(dir + "/out/robot1/wheel_odometry.tum");
  EXPECT_EQ(odometry.size(), simulation.step_count());
  const Trajectory truth = read_tum(dir + "/out/robot1/ground_truth.tum");
  EXPECT_EQ(truth.size(), simulation.step_count());
  EXPECT_EQ(csv_rows(dir + "/out/robot1/people.csv").empty(), false) << "two_halls has walkers near the start";
  fs::remove_all(dir);
}

}  // namespace
}  // namespace semmap::testing
