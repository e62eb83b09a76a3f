#include "launch_config.hpp"

#include <filesystem>
#include <fstream>

#include <unistd.h>

#include <gtest/gtest.h>

#include "builtin_components.hpp"

namespace semmap::launcher {
namespace {

namespace fs = std::filesystem;

class LaunchConfigTest : public ::testing::Test {
 protected:
  std::string write(const std::string& yaml) {
    // The process id in the name: ctest runs each case in its own process, at the same time.
    const fs::path path = fs::temp_directory_path() / ("semmap_launch_config_" + std::to_string(::getpid()) + "_" +
                                                       std::to_string(counter_++) + ".yaml");
    std::ofstream(path) << yaml;
    paths_.push_back(path);
    return path.string();
  }
  void TearDown() override {
    for (const auto& p : paths_) fs::remove(p);
  }
  std::string error_of(const std::string& yaml) {
    try {
      read_launch_config(write(yaml), registry_);
    } catch (const config::ConfigError& e) {
      const std::string what = e.what();
      return what.substr(what.find(".yaml") + 5);  // without the temp file name
    }
    return "no error";
  }
  runtime::ComponentRegistry registry_ = builtin_components();
  std::vector<fs::path> paths_;
  int counter_ = 0;
};

TEST_F(LaunchConfigTest, TheShippedConfigsAreValid) {
  for (const char* name : {"demo.yaml", "one_robot.yaml", "fleet_two_robots.yaml", "fleet_server.yaml", "robot.yaml"}) {
    const LaunchConfig config = read_launch_config(std::string(SEMMAP_SOURCE_DIR) + "/config/" + name, registry_);
    EXPECT_FALSE(config.components.empty()) << name;
  }
}

TEST_F(LaunchConfigTest, ReadsRobotsComponentsAndPolicy) {
  const LaunchConfig config = read_launch_config(write(
      "dds: {domain_id: 7}\n"
      "launch: {run_until_done: [r1/player], linger_s: 2, restart: {max_restarts: 2, backoff_initial_s: 1, backoff_max_s: 4}}\n"
      "robots:\n"
      "  - id: r1\n    components:\n"
      "      - {type: player, process: own}\n"
      "      - {name: rec, type: recorder, params: {out_dir: /tmp/x, topics: [{topic: semmap/scans}]}}\n"),
      registry_);
  EXPECT_EQ(config.dds.domain_id, 7);
  EXPECT_EQ(config.linger_s, 2.0);
  EXPECT_EQ(config.restart.max_restarts, 2);
  ASSERT_EQ(config.components.size(), 2u);
  EXPECT_EQ(config.components[0].full_name(), "r1/player");
  EXPECT_TRUE(config.components[0].own_process);
  EXPECT_EQ(config.components[1].full_name(), "r1/rec");
  EXPECT_FALSE(config.components[1].own_process);
  EXPECT_NE(config.components[1].configured, nullptr);
}

TEST_F(LaunchConfigTest, EachErrorNamesItsKey) {
  const std::string one_player = "robots:\n  - id: r1\n    components:\n      - {type: player}\n";
  EXPECT_EQ(error_of("dds: {domain_id: 300}\n" + one_player), ":1: dds.domain_id: must be in [0, 232] (got 300)");
  EXPECT_EQ(error_of("dds: {profile: default}\n" + one_player).substr(0, 24), ":1: dds.profile: unknown");
  EXPECT_EQ(error_of("dds: {domian_id: 3}\n" + one_player),
            ":1: dds.domian_id: unknown key (expected one of: domain_id interfaces peers profile profiles_file security)");
  EXPECT_EQ(error_of("launch: {run_until_done: [r1/recorder]}\n" + one_player),
            ":1: launch.run_until_done: 'r1/recorder' is not a component of this config (robot/name)");
  EXPECT_EQ(error_of("launch: {restart: {max_restarts: -1}}\n" + one_player),
            ":1: launch.restart.max_restarts: must be in [0, 1000] (got -1)");
  EXPECT_EQ(error_of("robots:\n  - id: r1\n    components:\n      - {type: player, process: fork}\n"),
            ":4: robots[0].components[0].process: must be inline (a thread of the launcher) or own (a process of its "
            "own), got fork");
  EXPECT_EQ(error_of("robots:\n  - id: r1\n    components:\n      - {type: player}\n      - {type: player}\n"),
            ":5: robots[0].components[1].name: component 'r1/player' is listed twice (give it another name)");
  EXPECT_EQ(error_of("robots:\n  - id: r1\n    components: []\n  - id: r1\n    components: []\n"),
            ":4: robots[1].id: robot 'r1' is listed twice");
  EXPECT_EQ(error_of("robots: []\n"), ":1: robots: no components to run");
  EXPECT_EQ(error_of("robot:\n  - id: r1\n"), ":1: robots: missing required key (a list of mappings)");
  EXPECT_EQ(error_of("robots:\n  - id: r1\n    components:\n      - {type: player, params: {loops: many}}\n"),
            ":4: robots[0].components[0].params.loops: expected an integer, got 'many'");
}

// Issue 18: bounded waits (1e300 s overflowed the steady clock: "restarting in 1e+300 s" restarted
// at once, linger 1e300 stopped at once), robot ids that are one safe word, duplicate keys, limits.
TEST_F(LaunchConfigTest, WaitsRestartsAndRobotIdsAreBounded) {
  const std::string one_player = "robots:\n  - id: r1\n    components:\n      - {type: player}\n";
  EXPECT_EQ(error_of("launch: {restart: {backoff_initial_s: 1e300, backoff_max_s: 1e300}}\n" + one_player),
            ":1: launch.restart.backoff_initial_s: must be in [0, 86400] (got 1e+300)");
  EXPECT_EQ(error_of("launch: {restart: {backoff_max_s: 1e300}}\n" + one_player),
            ":1: launch.restart.backoff_max_s: must be in [0, 86400] (got 1e+300)");
  EXPECT_EQ(error_of("launch: {restart: {reset_after_s: 1e300}}\n" + one_player),
            ":1: launch.restart.reset_after_s: must be in [0, 86400] (got 1e+300)");
  EXPECT_EQ(error_of("launch: {restart: {max_restarts: 2000000000}}\n" + one_player),
            ":1: launch.restart.max_restarts: must be in [0, 1000] (got 2000000000)");
  EXPECT_EQ(error_of("launch: {linger_s: 1e300}\n" + one_player), ":1: launch.linger_s: must be in [0, 86400] (got 1e+300)");
  EXPECT_EQ(error_of("launch: {linger_s: -1}\n" + one_player), ":1: launch.linger_s: must be in [0, 86400] (got -1)");
  EXPECT_EQ(error_of("robots:\n  - id: ../x\n    components:\n      - {type: player}\n"),
            ":2: robots[0].id: robot id '../x' is not 1 to 64 of A-Z a-z 0-9 _ - (4 bytes)");
  EXPECT_EQ(error_of("robots:\n  - id: \"r1\\nINFO forged\"\n    components:\n      - {type: player}\n"),
            ":2: robots[0].id: robot id 'r1\\x0aINFO forged' is not 1 to 64 of A-Z a-z 0-9 _ - (14 bytes)");
  EXPECT_EQ(error_of("robots:\n  - id: \"\"\n    components:\n      - {type: player}\n"),
            ":2: robots[0].id: the robot id is empty (1 to 64 of A-Z a-z 0-9 _ -)");
  EXPECT_EQ(error_of("robots:\n  - id: " + std::string(65, 'a') + "\n    components:\n      - {type: player}\n").substr(0, 30),
            ":2: robots[0].id: robot id 'aa");
}

TEST_F(LaunchConfigTest, DuplicateKeysAndASecondRobotsBlockAreRefused) {
  EXPECT_EQ(error_of("robots:\n  - id: r1\n    components:\n      - {type: player}\n"
                     "robots:\n  - id: r2\n    components:\n      - {type: player}\n"),
            ":5: robots: duplicate key (first at line 1)");
  EXPECT_EQ(error_of("robots:\n  - id: r1\n    components:\n      - type: player\n        params:\n"
                     "          rate_hz: 5\n          rate_hz: 50\n"),
            ":7: robots[0].components[0].params.rate_hz: duplicate key (first at line 6)");
}

TEST_F(LaunchConfigTest, LimitsSectionIsReadStrictlyIntoTheConfig) {
  const std::string one_player = "robots:\n  - id: r1\n    components:\n      - {type: player}\n";
  const LaunchConfig config =
      read_launch_config(write("limits: {max_grid_cells: 400000000, max_file_bytes: 1000}\n" + one_player), registry_);
  EXPECT_EQ(config.limits.max_grid_cells, 400000000u);
  EXPECT_EQ(config.limits.max_file_bytes, 1000u);
  EXPECT_EQ(config.limits.max_cloud_points, ResourceLimits{}.max_cloud_points);
  EXPECT_EQ(error_of("limits: {max_grid_cell: 4}\n" + one_player).substr(0, 40), ":1: limits.max_grid_cell: unknown key (e");
  EXPECT_EQ(error_of("limits: {max_elements: 0}\n" + one_player), ":1: limits.max_elements: must be > 0 (got 0)");
  EXPECT_EQ(error_of("limits: {max_elements: -5}\n" + one_player),
            ":1: limits.max_elements: expected a non-negative integer, got '-5'");
}

// --check verifies what the config names: DDS profiles, and output folders that can be created.
TEST_F(LaunchConfigTest, NamedFilesAndOutputFoldersAreChecked) {
  const fs::path dir = fs::temp_directory_path() / ("semmap_launch_files_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "file") << "x";
  const std::string player = "robots:\n  - id: r1\n    components:\n      - {type: player}\n";
  EXPECT_EQ(error_of("dds: {profiles_file: " + (dir / "none.xml").string() + "}\n" + player),
            ":1: dds.profiles_file: cannot read the DDS profiles: " + (dir / "none.xml").string() +
                ": cannot open the file: No such file or directory");
  EXPECT_EQ(error_of("robots:\n  - id: r1\n    components:\n      - {type: occupancy, params: {out_dir: " +
                     (dir / "file/rec").string() + "}}\n"),
            ":4: robots[0].components[0].params.out_dir: " + (dir / "file/rec").string() + ": cannot be created: " +
                (dir / "file").string() + " exists and is not a folder");
  EXPECT_EQ(error_of("robots:\n  - id: r1\n    components:\n      - {type: report, params: {out_dir: " +
                     (dir / "file").string() + "}}\n"),
            ":4: robots[0].components[0].params.out_dir: " + (dir / "file").string() +
                ": the output folder exists and is not a folder");
  const LaunchConfig config = read_launch_config(
      write("robots:\n  - id: r1\n    components:\n      - {type: report, params: {out_dir: " + (dir / "a/b").string() + "}}\n"),
      registry_);
  ASSERT_EQ(config.output_dirs.size(), 1u);
  EXPECT_EQ(config.output_dirs[0].second, (dir / "a/b").string());
  EXPECT_FALSE(fs::exists(dir / "a")) << "checking creates nothing";
  fs::remove_all(dir);
}

}  // namespace
}  // namespace semmap::launcher
