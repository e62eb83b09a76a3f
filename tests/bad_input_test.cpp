// Bad input to the real launcher: clear one-line messages, the right exit codes, no crash.
#include <signal.h>

#include <filesystem>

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
  EXPECT_EQ(run.output, "semmap-launch: " + dir + "/c.yaml:6: robots[0].components[0].params.rate_hz: must be > 0 (got -2)\n");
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
  const std::string dir = make_temp_dir("throw");
  write_file(dir + "/not_a_dir", "a file where the recorder wants a directory\n");
  write_file(dir + "/c.yaml",
             "launch: {run_until_done: [r1/player], linger_s: 0.2}\n"
             "robots:\n"
             "  - id: r1\n    components:\n"
             "      - {type: player, params: {rate_hz: 50, wait_for_readers: 2, synthetic: {scan_count: 10, points_per_ring: 100}}}\n"
             "      - {type: recorder, params: {out_dir: " + dir + "/out, topics: [{topic: semmap/scans}]}}\n"
             "  - id: r2\n    components:\n"
             "      - {type: recorder, params: {out_dir: " + dir + "/not_a_dir, all_robots: true, topics: [{topic: semmap/scans}]}}\n");
  const LauncherRun run = run_launcher({dir + "/c.yaml"}, dir);
  EXPECT_EQ(run.exit_code, 1) << run.output;  // r2/recorder failed for good
  EXPECT_NE(run.output.find("ERROR r2/recorder: failed: "), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("INFO  r1/player: done (published 10 scans"), std::string::npos) << run.output;
  EXPECT_EQ(csv_rows(dir + "/out/r1/scans/index.csv").size(), 10u);
  fs::remove_all(dir);
}

TEST(BadInput, AComponentWhoseEndOfRunWritesFailIsReportedAsFailed) {
  // The report writes its files when it stops; where it cannot, the run must not end as a success.
  const std::string dir = make_temp_dir("stop_failure");
  write_file(dir + "/not_a_dir", "a file where the report wants a directory\n");
  write_file(dir + "/c.yaml",
             "launch: {run_until_done: [r1/player], linger_s: 0.2}\n"
             "robots:\n"
             "  - id: r1\n    components:\n"
             "      - {type: player, params: {rate_hz: 50, synthetic: {scan_count: 5, points_per_ring: 100}}}\n"
             "      - {type: report, params: {out_dir: " + dir + "/not_a_dir/report}}\n");
  const LauncherRun run = run_launcher({dir + "/c.yaml"}, dir);
  EXPECT_EQ(run.exit_code, 1) << run.output;
  EXPECT_NE(run.output.find("ERROR r1/report: failed while stopping: report: "), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("not_a_dir"), std::string::npos) << run.output;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace semmap::testing
