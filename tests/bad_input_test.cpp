// Bad input to the real launcher: clear one-line messages, the right exit codes, no crash.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <set>

#include <gtest/gtest.h>

#include "process_harness.hpp"
#include "semmap/core/pcd.hpp"

namespace semmap::testing {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

struct LauncherRun {
  int exit_code;
  std::string output;
};

LauncherRun run_launcher(const std::vector<std::string>& args, const std::string& dir) {
  std::vector<std::string> argv = {launcher_path()};
  argv.insert(argv.end(), args.begin(), args.end());
  LaunchedProcess process(argv, unique_domain_id(), dir + "/out.log");
  const int code = process.wait(60s);
  return {code, process.log()};
}

std::size_t line_count(const std::string& text) { return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n')); }

TEST(BadInput, MissingConfigExitsWithTwoAndOneLine) {
  const std::string dir = make_temp_dir("missing");
  const LauncherRun run = run_launcher({dir + "/nope.yaml"}, dir);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(run.output, "semmap-launch: " + dir + "/nope.yaml: cannot read the config file\n");
  fs::remove_all(dir);
}

TEST(BadInput, UnknownKeyIsNamedWithItsPath) {
  const std::string dir = make_temp_dir("unknown_key");
  write_file(dir + "/c.yaml",
             "robots:\n  - id: r1\n    components:\n      - type: player\n        params: {rate_hz: 5, rate: 3}\n");
  const LauncherRun run = run_launcher({"--check", dir + "/c.yaml"}, dir);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(line_count(run.output), 1u) << run.output;
  EXPECT_NE(run.output.find("c.yaml:5: robots[0].components[0].params.rate: unknown key"), std::string::npos) << run.output;
  fs::remove_all(dir);
}

// A period of 1e300 s is a finite number but overflows the steady clock's duration when added
// to now: every component's period is capped at a day and the key is named.
TEST(BadInput, HugePeriodsAreRefusedAtConfigureNamingTheKey) {
  const std::string dir = make_temp_dir("bad_period");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"occupancy", "publish_period_s"}, {"declutter", "period_s"}, {"shelves", "period_s"},
      {"flow", "period_s"},              {"storage", "period_s"},   {"pose_graph", "map_period_s"},
      {"fleet_map", "map_period_s"}};
  for (const auto& [type, key] : cases) {
    const std::string robot = type == "fleet_map" ? "fleet" : "r1";
    const std::string extra = type == "fleet_map" ? ", robots: [{id: r1}]"
                              : type == "shelves" ? ", site: " + std::string(SEMMAP_SOURCE_DIR) + "/config/sites/coop.yaml"
                                                  : "";
    write_file(dir + "/c.yaml", "robots:\n  - id: " + robot + "\n    components:\n      - type: " + type +
                                    "\n        params: {" + key + ": 1e300" + extra + "}\n");
    LaunchedProcess check({launcher_path(), "--check", dir + "/c.yaml"}, unique_domain_id(), dir + "/check.log");
    EXPECT_EQ(check.wait(30s), 2) << type << ": " << check.log();
    EXPECT_NE(check.log().find("params." + key + ": must be"), std::string::npos) << type << ": " << check.log();
  }
  fs::remove_all(dir);
}

TEST(BadInput, OutOfRangeValueNamesKeyAndRule) {
  const std::string dir = make_temp_dir("range");
  write_file(dir + "/c.yaml", "robots:\n  - id: r1\n    components:\n      - type: player\n        params:\n          rate_hz: -2\n");
  const LauncherRun run = run_launcher({"--check", dir + "/c.yaml"}, dir);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(run.output, "semmap-launch: " + dir + "/c.yaml:6: robots[0].components[0].params.rate_hz: must be in [0.001, 10000] (got -2)\n");
  fs::remove_all(dir);
}

TEST(BadInput, UnknownComponentTypeListsTheKnownOnes) {
  const std::string dir = make_temp_dir("type");
  write_file(dir + "/c.yaml", "robots:\n  - id: r1\n    components:\n      - type: lidar_driver\n");
  const LauncherRun run = run_launcher({"--check", dir + "/c.yaml"}, dir);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.output.find("unknown component type 'lidar_driver' (known types: declutter, fleet_map, flow, occupancy, odometry, places, player, pose_graph, recorder, report, shelves, sim, storage)"), std::string::npos)
      << run.output;
}

TEST(BadInput, OccupancyBandUpsideDownIsNamedWithFileLineAndKey) {
  const std::string dir = make_temp_dir("band");
  write_file(dir + "/c.yaml",
             "robots:\n  - id: r1\n    components:\n      - type: occupancy\n        params: {h_min_m: 2.5, h_max_m: 2.0}\n");
  const LauncherRun run = run_launcher({"--check", dir + "/c.yaml"}, dir);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.output.find("h_min_m"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("must be below h_max_m (got h_min_m 2.5 m, h_max_m 2 m)"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find(dir + "/c.yaml:5"), std::string::npos) << run.output;
  fs::remove_all(dir);
}

TEST(BadInput, ShelvesParamsAreNamedWithFileLineAndKey) {
  const std::string dir = make_temp_dir("shelves_params");
  // Inline site keys: the launch config's own line and key.
  write_file(dir + "/inline.yaml",
             "robots:\n  - id: r1\n    components:\n      - type: shelves\n        params:\n          name: test\n"
             "          pallet: {along_m: -0.8, depth_m: 1.2}\n");
  LauncherRun run = run_launcher({"--check", dir + "/inline.yaml"}, dir);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(run.output, "semmap-launch: " + dir +
                            "/inline.yaml:7: robots[0].components[0].params.pallet.along_m: must be > 0 (got -0.8)\n");
  // A site profile, relative to the config file: both the launch config's key and the profile's.
  fs::create_directories(dir + "/sites");
  write_file(dir + "/sites/bad.yaml", "name: bad\npallet: {along_m: 0.8, depth_m: 1.2}\nradius: 0.3\n");
  write_file(dir + "/site.yaml",
             "robots:\n  - id: r1\n    components:\n      - type: shelves\n        params: {site: sites/bad.yaml}\n");
  run = run_launcher({"--check", dir + "/site.yaml"}, dir);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(line_count(run.output), 1u) << run.output;
  EXPECT_NE(run.output.find(dir + "/site.yaml:5: robots[0].components[0].params.site: "), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("sites/bad.yaml:3: radius: unknown key"), std::string::npos) << run.output;
  // The node's own params.
  write_file(dir + "/period.yaml",
             "robots:\n  - id: r1\n    components:\n      - type: shelves\n"
             "        params: {site: sites/bad.yaml, period_s: -1}\n");
  write_file(dir + "/sites/bad.yaml", "name: good\npallet: {along_m: 0.8, depth_m: 1.2}\n");
  run = run_launcher({"--check", dir + "/period.yaml"}, dir);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(run.output, "semmap-launch: " + dir + "/period.yaml:5: robots[0].components[0].params.period_s: must be in [0, 86400] (got -1)\n");
  fs::remove_all(dir);
}

TEST(BadInput, DeclutterParamsAreNamedWithFileLineAndKey) {
  const std::string dir = make_temp_dir("declutter_params");
  write_file(dir + "/range.yaml",
             "robots:\n  - id: r1\n    components:\n      - type: declutter\n        params: {peak_height: 2}\n");
  LauncherRun run = run_launcher({"--check", dir + "/range.yaml"}, dir);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(run.output, "semmap-launch: " + dir +
                            "/range.yaml:5: robots[0].components[0].params.peak_height: must be in [0, 1] (got 2)\n");
  write_file(dir + "/typo.yaml",
             "robots:\n  - id: r1\n    components:\n      - type: declutter\n        params: {filter_levl: 0.2}\n");
  run = run_launcher({"--check", dir + "/typo.yaml"}, dir);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.output.find("params.filter_levl: unknown key"), std::string::npos) << run.output;
  write_file(dir + "/good.yaml",
             "robots:\n  - id: r1\n    components:\n      - type: declutter\n"
             "        params: {period_s: 2, automatic_threshold: false, filter_level: 0.3, out_dir: out}\n");
  run = run_launcher({"--check", dir + "/good.yaml"}, dir);
  EXPECT_EQ(run.exit_code, 0) << run.output;
  fs::remove_all(dir);
}

TEST(BadInput, ValidConfigPassesTheCheck) {
  const std::string dir = make_temp_dir("check");
  const LauncherRun run = run_launcher({"--check", std::string(SEMMAP_SOURCE_DIR) + "/config/demo.yaml"}, dir);
  EXPECT_EQ(run.exit_code, 0) << run.output;
  fs::remove_all(dir);
}

class TruncatedScan : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = make_temp_dir("truncated");
    fs::create_directories(dir_ + "/scans");
    PointCloud cloud;
    cloud.points = {{1, 2, 3}, {4, 5, 6}, {7, 8, 9}};
    for (int i = 0; i < 4; ++i) write_pcd(dir_ + "/scans/" + std::to_string(i) + ".pcd", cloud);
    fs::resize_file(dir_ + "/scans/2.pcd", fs::file_size(dir_ + "/scans/2.pcd") - 5);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string config(const std::string& policy) {
    return "launch: {run_until_done: [r1/player], linger_s: 0.5}\n"
           "robots:\n  - id: r1\n    components:\n"
           "      - {type: player, params: {source: pcd_directory, path: " + dir_ + "/scans, rate_hz: 20, qos: lossless, "
           "wait_for_readers: 1, on_bad_scan: " + policy + "}}\n"
           "      - {type: recorder, params: {out_dir: " + dir_ + "/out, topics: [{topic: semmap/scans, qos: lossless}]}}\n";
  }
  std::string dir_;
};

TEST_F(TruncatedScan, SkipPolicyNamesTheFileAndPlaysTheRest) {
  write_file(dir_ + "/c.yaml", config("skip"));
  const LauncherRun run = run_launcher({dir_ + "/c.yaml"}, dir_);
  EXPECT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("WARN  r1/player: skipping a bad scan: " + dir_ + "/scans/2.pcd: truncated"), std::string::npos)
      << run.output;
  EXPECT_EQ(csv_rows(dir_ + "/out/r1/scans/index.csv").size(), 3u);
}

TEST_F(TruncatedScan, StopPolicyFailsThePlayerAndTheRun) {
  write_file(dir_ + "/c.yaml", config("stop"));
  const LauncherRun run = run_launcher({dir_ + "/c.yaml"}, dir_);
  EXPECT_EQ(run.exit_code, 1) << run.output;
  EXPECT_NE(run.output.find("ERROR r1/player: failed: stopping at a bad scan: " + dir_ + "/scans/2.pcd: truncated"),
            std::string::npos)
      << run.output;
  EXPECT_EQ(csv_rows(dir_ + "/out/r1/scans/index.csv").size(), 2u);
}

TEST(BadInput, AFailingComponentIsReportedAndTheOthersKeepRunning) {
  // (An unwritable out_dir is refused at start now: r2's player fails at run time instead, at a
  // truncated scan with on_bad_scan: stop.)
  const std::string dir = make_temp_dir("throw");
  fs::create_directories(dir + "/scans");
  PointCloud cloud;
  cloud.points = {{1, 2, 3}, {4, 5, 6}};
  write_pcd(dir + "/scans/0.pcd", cloud);
  fs::resize_file(dir + "/scans/0.pcd", fs::file_size(dir + "/scans/0.pcd") - 5);
  write_file(dir + "/c.yaml",
             "launch: {run_until_done: [r1/player], linger_s: 0.2}\n"
             "robots:\n"
             "  - id: r1\n    components:\n"
             "      - {type: player, params: {rate_hz: 50, wait_for_readers: 1, synthetic: {scan_count: 10, points_per_ring: 100}}}\n"
             "      - {type: recorder, params: {out_dir: " + dir + "/out, topics: [{topic: semmap/scans}]}}\n"
             "  - id: r2\n    components:\n"
             "      - {type: player, params: {source: pcd_directory, path: " + dir + "/scans, on_bad_scan: stop}}\n");
  const LauncherRun run = run_launcher({dir + "/c.yaml"}, dir);
  EXPECT_EQ(run.exit_code, 1) << run.output;  // r2/player failed for good
  EXPECT_NE(run.output.find("ERROR r2/player: failed: "), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("INFO  r1/player: done (published 10 scans"), std::string::npos) << run.output;
  EXPECT_EQ(csv_rows(dir + "/out/r1/scans/index.csv").size(), 10u);
  fs::remove_all(dir);
}

TEST(BadInput, AComponentWhoseEndOfRunWritesFailIsReportedAsFailed) {
  // The report writes its files when it stops; where it cannot, the run must not end as a success.
  // (An out_dir that cannot be created is refused at start now: here the folder is fine but a
  // folder stands where summary.json goes.)
  const std::string dir = make_temp_dir("stop_failure");
  fs::create_directories(dir + "/report/summary.json");
  write_file(dir + "/c.yaml",
             "launch: {run_until_done: [r1/player], linger_s: 0.2}\n"
             "robots:\n"
             "  - id: r1\n    components:\n"
             "      - {type: player, params: {rate_hz: 50, synthetic: {scan_count: 5, points_per_ring: 100}}}\n"
             "      - {type: report, params: {out_dir: " + dir + "/report}}\n");
  const LauncherRun run = run_launcher({dir + "/c.yaml"}, dir);
  EXPECT_EQ(run.exit_code, 1) << run.output;
  EXPECT_NE(run.output.find("ERROR r1/report: failed while stopping: report: "), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("summary.json"), std::string::npos) << run.output;
  fs::remove_all(dir);
}

// Issue 18: --check verifies the files a config names and that its output folders can be
// created; a duplicate key fails it (before, the first value won and robot r2 never ran).
TEST(BadInput, CheckVerifiesNamedFilesOutputFoldersAndDuplicateKeys) {
  const std::string dir = make_temp_dir("check_files");
  write_file(dir + "/file", "a file where a folder would go\n");
  const std::string robot = "robots:\n  - id: r1\n    components:\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"dds: {profiles_file: profiles.xml}\n" + robot + "      - {type: player}\n",
       "c.yaml:1: dds.profiles_file: cannot read the DDS profiles: " + dir + "/profiles.xml: cannot open the file"},
      {robot + "      - {type: sim, params: {world: worlds/none.yaml}}\n", dir + "/worlds/none.yaml"},
      {robot + "      - {type: shelves, params: {site: sites/none.yaml}}\n", dir + "/sites/none.yaml"},
      {robot + "      - {type: declutter, params: {out_dir: file/out}}\n",
       "c.yaml:4: robots[0].components[0].params.out_dir: " + dir + "/file/out: cannot be created: " + dir +
           "/file exists and is not a folder"},
      {robot + "      - {type: report, params: {out_dir: file}}\n",
       "params.out_dir: " + dir + "/file: the output folder exists and is not a folder"},
      {robot + "      - {type: player}\nrobots:\n  - id: r2\n    components:\n      - {type: player}\n",
       "c.yaml:5: robots: duplicate key (first at line 1)"},
      {robot + "      - {type: player, params: {rate_hz: 5, rate_hz: 50}}\n",
       "c.yaml:4: robots[0].components[0].params.rate_hz: duplicate key (first at line 4)"},
      {"launch: {restart: {backoff_initial_s: 1e300, backoff_max_s: 1e300}}\n" + robot + "      - {type: player}\n",
       "launch.restart.backoff_initial_s: must be in [0, 86400] (got 1e+300)"},
      {"launch: {linger_s: 1e300}\n" + robot + "      - {type: player}\n", "launch.linger_s: must be in [0, 86400]"},
      {"robots:\n  - id: ../../x\n    components:\n      - {type: player}\n",
       "c.yaml:2: robots[0].id: robot id '../../x' is not 1 to 64 of A-Z a-z 0-9 _ -"},
  };
  for (const auto& [yaml, expected] : cases) {
    write_file(dir + "/c.yaml", yaml);
    const LauncherRun run = run_launcher({"--check", dir + "/c.yaml"}, dir);
    EXPECT_EQ(run.exit_code, 2) << yaml << run.output;
    EXPECT_EQ(line_count(run.output), 1u) << run.output;
    EXPECT_NE(run.output.find(expected), std::string::npos) << yaml << run.output;
  }
  EXPECT_FALSE(fs::exists(dir + "/out")) << "--check creates nothing";
  fs::remove_all(dir);
}

// A short recording run: a player publishing slowly and a recorder.
std::string slow_recording_config(const std::string& dir) {
  return "robots:\n  - id: r1\n    components:\n"
         "      - {type: player, params: {rate_hz: 20, wait_for_readers: 1, synthetic: {scan_count: 1000, points_per_ring: 50, speed_mps: 0}}}\n"
         "      - {type: recorder, params: {out_dir: " + dir + "/out, topics: [{topic: semmap/scans}]}}\n";
}

// The Fast DDS shared-memory segments a running process has mapped: /dev/shm/fastrtps_<random>,
// one per participant (16 MiB each), named by nothing but this process's participants, so other
// tests running at the same time cannot make them appear or vanish. The port files
// (fastrtps_port<N>, one per domain and port) are left out: Fast DDS keeps them by design and
// checks them for dead users when a port is opened again.
std::vector<std::string> shm_segments_mapped_by(pid_t pid) {
  std::ifstream maps("/proc/" + std::to_string(pid) + "/maps");
  std::set<std::string> segments;
  for (std::string line; std::getline(maps, line);) {
    const std::size_t at = line.find("/dev/shm/fastrtps_");
    if (at == std::string::npos || line.compare(at, 22, "/dev/shm/fastrtps_port") == 0) continue;
    segments.insert(line.substr(at));
  }
  return {segments.begin(), segments.end()};
}

// SIGHUP (a closed terminal or ssh session) ends the run like SIGTERM: summary printed, outputs
// flushed, shared memory released, rc 0 (it used to die at once with 129 and leave its 16 MiB
// segments behind).
TEST(BadInput, SighupEndsTheRunCleanly) {
  const std::string dir = make_temp_dir("sighup");
  write_file(dir + "/c.yaml", slow_recording_config(dir));
  LaunchedProcess launcher({launcher_path(), dir + "/c.yaml"}, unique_domain_id(), dir + "/out.log");
  ASSERT_TRUE(eventually([&] { return csv_rows(dir + "/out/r1/scans/index.csv").size() >= 2; }, 20s)) << launcher.log();
  const std::vector<std::string> segments = shm_segments_mapped_by(launcher.pid());
  ASSERT_FALSE(segments.empty()) << "the launcher maps no Fast DDS segment: is the shared-memory transport off?";
  launcher.signal(SIGHUP);
  EXPECT_EQ(launcher.wait(20s), 0) << launcher.log();
  const std::string log = launcher.log();
  EXPECT_NE(log.find("stopping: received SIGHUP"), std::string::npos) << log;
  EXPECT_NE(log.find("summary: r1/recorder"), std::string::npos) << log;
  EXPECT_NE(log.find("INFO  launcher: finished"), std::string::npos) << log;
  EXPECT_GE(csv_rows(dir + "/out/r1/scans/index.csv").size(), 2u);
  for (const std::string& segment : segments) {
    EXPECT_FALSE(fs::exists(segment)) << segment << " left behind";
    EXPECT_FALSE(fs::exists(segment + "_el")) << segment << "_el (its lock) left behind";
  }
  fs::remove_all(dir);
}

// `semmap-launch cfg 2>&1 | head -2`: the reader goes away; the launcher must not die of SIGPIPE
// (rc 141, no outputs) but run to its end and stop cleanly on SIGTERM.
TEST(BadInput, AClosedOutputPipeDoesNotKillTheLauncher) {
  const std::string dir = make_temp_dir("sigpipe");
  write_file(dir + "/c.yaml", slow_recording_config(dir));
  int fds[2];
  ASSERT_EQ(::pipe(fds), 0);
  ::close(fds[0]);
  const std::string launcher = launcher_path(), config = dir + "/c.yaml";
  const std::string domain = "SEMMAP_DOMAIN_ID=" + std::to_string(unique_domain_id());
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::signal(SIGPIPE, SIG_DFL);
    ::dup2(fds[1], STDOUT_FILENO);
    ::dup2(fds[1], STDERR_FILENO);
    ::putenv(const_cast<char*>(domain.c_str()));
    ::execl(launcher.c_str(), launcher.c_str(), config.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  ::close(fds[1]);
  const bool recorded = eventually([&] { return csv_rows(dir + "/out/r1/scans/index.csv").size() >= 2; }, 20s);
  int status = 0;
  const bool died_early = ::waitpid(pid, &status, WNOHANG) == pid;
  if (!died_early) {
    ::kill(pid, SIGTERM);
    ::waitpid(pid, &status, 0);
  }
  EXPECT_FALSE(died_early) << "ended early, status " << status;
  EXPECT_TRUE(recorded);
  EXPECT_TRUE(WIFEXITED(status)) << "killed by signal " << (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
  if (WIFEXITED(status)) {
    EXPECT_EQ(WEXITSTATUS(status), 0);
  }
  fs::remove_all(dir);
}

// process: own runs the launcher's binary again. When that file is deleted (or replaced by a
// rebuild) during the run, a restart still runs the same build (/proc/self/exe): no
// "exited with code 127" loop ending in rc 0.
TEST(BadInput, OwnProcessRestartsSurviveTheBinaryBeingDeleted) {
  const std::string dir = make_temp_dir("binary_gone");
  fs::copy_file(launcher_path(), dir + "/semmap-launch");
  fs::permissions(dir + "/semmap-launch", fs::perms::owner_all);
  fs::create_directories(dir + "/scans");
  PointCloud cloud;
  cloud.points = {{1, 2, 3}, {4, 5, 6}};
  write_pcd(dir + "/scans/0.pcd", cloud);
  fs::resize_file(dir + "/scans/0.pcd", fs::file_size(dir + "/scans/0.pcd") - 5);
  write_file(dir + "/c.yaml",
             "launch: {restart: {max_restarts: 1, backoff_initial_s: 0.5}}\n"
             "robots:\n  - id: r1\n    components:\n"
             "      - {type: player, process: own, params: {source: pcd_directory, path: " + dir + "/scans, on_bad_scan: stop}}\n");
  LaunchedProcess launcher({dir + "/semmap-launch", dir + "/c.yaml"}, unique_domain_id(), dir + "/out.log");
  ASSERT_TRUE(eventually([&] { return launcher.log().find("restarting in") != std::string::npos; }, 20s)) << launcher.log();
  fs::remove(dir + "/semmap-launch");
  EXPECT_EQ(launcher.wait(20s), 1) << launcher.log();  // the player fails for good after its restart
  const std::string log = launcher.log();
  EXPECT_NE(log.find("process restarted"), std::string::npos) << log;
  EXPECT_EQ(log.find("code 127"), std::string::npos) << log;
  EXPECT_NE(log.find("failed for good"), std::string::npos) << log;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace semmap::testing
