#include "launch_config.hpp"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "builtin_components.hpp"

namespace semmap::launcher {
namespace {

namespace fs = std::filesystem;

class LaunchConfigTest : public ::testing::Test {
 protected:
  std::string write(const std::string& yaml) {
    const fs::path path = fs::temp_directory_path() / ("semmap_launch_config_" + std::to_string(counter_++) + ".yaml");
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
            ":1: launch.restart.max_restarts: must be >= 0 (got -1)");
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

}  // namespace
}  // namespace semmap::launcher
