// The places component under the launcher: the simulator's scans in, categories out: published on
// semmap/places (the recorder writes what arrives) and places.json written on stop.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "process_harness.hpp"

namespace semmap::testing {
namespace {

using namespace std::chrono_literals;

TEST(PlacesSystem, CategorisesTheSimulatorsScansUnderTheLauncher) {
  const std::string dir = make_temp_dir("places_system");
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
             "          simulation: {duration_s: 3.0, lidar: {azimuth_step_deg: 1.0}}\n"
             "      - type: places\n"
             "        params:\n"
             "          delta: 0.05\n"
             "          scan_every: 2\n"
             "          period_s: 0.5\n"
             "          out_dir: " + dir + "/out\n"
             "      - type: recorder\n"
             "        params:\n"
             "          out_dir: " + dir + "/recorded\n"
             "          topics: [{topic: semmap/places}]\n");
  LaunchedProcess launcher({launcher_path(), dir + "/launch.yaml"}, unique_domain_id(), dir + "/launch.log");
  ASSERT_EQ(launcher.wait(90s), 0) << launcher.log();
  ASSERT_TRUE(std::filesystem::exists(dir + "/out/places.json")) << launcher.log();
  const auto places = nlohmann::json::parse(read_file(dir + "/out/places.json"));
  // 3 s at 10 Hz: 30 scans (the first at t = 0 or 0.1 s), every second one kept.
  EXPECT_GE(places["scans"].size(), 14u);
  EXPECT_LE(places["scans"].size(), 16u);
  EXPECT_GE(places["category_count"].get<int>(), 1);
  EXPECT_NE(launcher.log().find("categories"), std::string::npos) << launcher.log();
  // The last published sample is the categorisation places.json holds.
  const std::string recorded_path = dir + "/recorded/robot1/places.json";
  ASSERT_TRUE(std::filesystem::exists(recorded_path)) << launcher.log();
  const auto recorded = nlohmann::json::parse(read_file(recorded_path));
  EXPECT_EQ(recorded["category_count"], places["category_count"]);
  ASSERT_EQ(recorded["scans"].size(), places["scans"].size());
  for (std::size_t i = 0; i < places["scans"].size(); ++i) {
    EXPECT_EQ(recorded["scans"][i]["category"], places["scans"][i]["category"]) << i;
    // The component names scans as the recorder does: seq and stamp.
    EXPECT_EQ(recorded["scans"][i]["seq"], places["scans"][i]["seq"]) << i;
    EXPECT_EQ(recorded["scans"][i]["stamp_ns"], places["scans"][i]["stamp_ns"]) << i;
  }
  EXPECT_FALSE(csv_rows(dir + "/recorded/robot1/places.csv").empty());
  std::filesystem::remove_all(dir);
}

TEST(PlacesSystem, NonFiniteOrHugeParamsAreRefusedAtConfigure) {
  const std::string dir = make_temp_dir("places_params");
  // .inf, .nan and 1e400 the config reader refuses as numbers; 1e300 and 1e12 s are finite but
  // would overflow a clock duration: the component's own cap.
  for (const std::string& params : {std::string("{delta: .inf}"), std::string("{delta: .nan}"), std::string("{cell_m: 1e400}"),
                                    std::string("{period_s: .inf}"), std::string("{period_s: 1e300}"),
                                    std::string("{period_s: 1e12}"), std::string("{descriptor: rings}"),
                                    std::string("{openness_weight: 1.0}")}) {
    write_file(dir + "/c.yaml", "robots:\n  - id: r1\n    components:\n      - type: places\n        params: " + params + "\n");
    LaunchedProcess check({launcher_path(), "--check", dir + "/c.yaml"}, unique_domain_id(), dir + "/check.log");
    EXPECT_EQ(check.wait(30s), 2) << params << ": " << check.log();
    const std::string key = params.substr(1, params.find(':') - 1);
    const bool named = check.log().find("params." + key + ": must be") != std::string::npos ||
                       check.log().find("params." + key + ": expected a number") != std::string::npos ||
                       check.log().find("params." + key + ": value out of range") != std::string::npos;
    EXPECT_TRUE(named) << params << ": " << check.log();
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace semmap::testing
