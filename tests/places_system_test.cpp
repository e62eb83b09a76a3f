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
  }
  EXPECT_FALSE(csv_rows(dir + "/recorded/robot1/places.csv").empty());
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace semmap::testing
