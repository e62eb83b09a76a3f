// semmap places as a user runs it: aisle and hall scans (turned to different headings) in, two
// categories, places.json, dendrogram.png and positions.png out; the deltas it prints give the
// category counts it says; and what it says about bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "../components/places/tests/scenes.hpp"
#include "process_harness.hpp"
#include "semmap/core/pcd.hpp"

namespace semmap::testing {
namespace {

using nlohmann::json;

// An aisle (racks 1.5 m either side) or an open hall (floor and one far wall), turned by yaw.
PointCloud scene(bool aisle, double yaw_rad) {
  return places::testing::rotated(aisle ? places::testing::aisle_scan() : places::testing::hall_scan(), yaw_rad);
}

int category_count(const std::string& places_json_path) {
  return json::parse(read_file(places_json_path))["category_count"].get<int>();
}

// Six scans 000000..000005.pcd: three aisles, three halls, each at its own heading; poses and labels.
std::string write_aisles_and_halls(const std::string& tag) {
  const std::string dir = make_temp_dir(tag);
  std::filesystem::create_directories(dir + "/scans");
  std::string tum = "# t x y z qx qy qz qw\n";
  std::string labels = "seq,stamp_ns,kind\n";
  for (int i = 0; i < 6; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "/scans/%06d.pcd", i);
    write_pcd(dir + name, scene(i < 3, 0.7 * i));
    tum += std::to_string(i) + " " + std::to_string(i < 3 ? i : 20 + i) + " 0 0 0 0 0 1\n";
    labels += std::to_string(i) + "," + std::to_string(i) + "," + (i < 3 ? "aisle" : "hall") + "\n";
  }
  write_file(dir + "/poses.tum", tum);
  write_file(dir + "/labels.csv", labels);
  return dir;
}

TEST(PlacesTool, AislesAndHallsBecomeTwoCategoriesWhateverTheHeading) {
  const std::string dir = write_aisles_and_halls("places_tool");
  const ToolRun run =
      run_semmap({"places", "--scans", dir + "/scans", "--delta", "0.2", "--out", dir + "/out", "--poses", dir + "/poses.tum"}, dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const json places = json::parse(read_file(dir + "/out/places.json"));
  EXPECT_EQ(places["category_count"], 2) << run.out;
  ASSERT_EQ(places["scans"].size(), 6u);
  EXPECT_EQ(places["scans"][0]["file"], "000000.pcd");
  for (int i = 1; i < 3; ++i) EXPECT_EQ(places["scans"][i]["category"], places["scans"][0]["category"]) << i;
  for (int i = 4; i < 6; ++i) EXPECT_EQ(places["scans"][i]["category"], places["scans"][3]["category"]) << i;
  EXPECT_NE(places["scans"][0]["category"], places["scans"][3]["category"]);
  EXPECT_EQ(places["scans"][0]["path"].size(), 1u);
  EXPECT_EQ(places["descriptor"]["planar_azimuth_bins"], 12);
  EXPECT_EQ(places["descriptor"]["kind"], "ndt_histogram+openness");
  EXPECT_EQ(places["descriptor"]["bins"], 153);  // 144 NDT-histogram bins and 9 openness bins
  EXPECT_TRUE(std::filesystem::file_size(dir + "/out/dendrogram.png") > 0);
  EXPECT_TRUE(std::filesystem::file_size(dir + "/out/positions.png") > 0);
  // The seed's descriptor, selected by name, tells the two kinds of place apart too.
  const ToolRun seed = run_semmap(
      {"places", "--scans", dir + "/scans", "--delta", "0.1", "--descriptor", "ndt_histogram", "--out", dir + "/seed"}, dir);
  ASSERT_EQ(seed.exit_code, 0) << seed.err;
  const json seed_places = json::parse(read_file(dir + "/seed/places.json"));
  EXPECT_EQ(seed_places["descriptor"]["kind"], "ndt_histogram");
  EXPECT_EQ(seed_places["descriptor"]["bins"], 144);
  EXPECT_EQ(seed_places["category_count"], 2) << seed.out;
  std::filesystem::remove_all(dir);
}

TEST(PlacesTool, EachPrintedDeltaGivesItsCategoryCountWhenFedBack) {
  const std::string dir = write_aisles_and_halls("places_tool_deltas");
  const ToolRun run = run_semmap(
      {"places", "--scans", dir + "/scans", "--delta", "0.2", "--out", dir + "/out", "--labels", dir + "/labels.csv"}, dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("kind: 2 labels; ARI at delta 0.2 (2 categories): 1.000;"), std::string::npos) << run.out;
  // The table: "delta categories ARI(kind)" then one row per count; each delta as printed (6 digits).
  std::istringstream lines(run.out);
  std::string line;
  bool in_table = false;
  int rows = 0;
  while (std::getline(lines, line)) {
    if (line.rfind("delta ", 0) == 0) {
      in_table = true;
      continue;
    }
    if (!in_table || line.rfind("wrote", 0) == 0) continue;
    std::istringstream row(line);
    std::string delta;
    int count = 0;
    ASSERT_TRUE(row >> delta >> count) << line;
    const ToolRun again = run_semmap({"places", "--scans", dir + "/scans", "--delta", delta, "--out", dir + "/again"}, dir);
    ASSERT_EQ(again.exit_code, 0) << again.err;
    EXPECT_EQ(category_count(dir + "/again/places.json"), count) << "delta " << delta;
    ++rows;
  }
  EXPECT_GE(rows, 3) << run.out;  // 1, 2 and more categories: six distinct scans
  std::filesystem::remove_all(dir);
}

TEST(PlacesTool, BadInputGetsClearMessages) {
  const std::string dir = make_temp_dir("places_tool_bad");
  write_pcd(dir + "/a.pcd", scene(true, 0));
  write_pcd(dir + "/empty.pcd", PointCloud{});

  {
    ToolRun run = run_semmap({"places", dir + "/a.pcd", "--delta", "0.1", "--descriptor", "rings", "--out", dir + "/out"}, dir);
    EXPECT_EQ(run.exit_code, 2);
    EXPECT_NE(run.err.find("--descriptor: \"rings\" is not a descriptor"), std::string::npos) << run.err;
    run = run_semmap({"places", dir + "/a.pcd", "--delta", "0.1", "--openness-weight", "1", "--out", dir + "/out"}, dir);
    EXPECT_EQ(run.exit_code, 2);
    EXPECT_NE(run.err.find("--openness-weight: must be in (0, 1)"), std::string::npos) << run.err;
  }
  for (const char* delta : {"0", "inf", "-1", "nan"}) {
    ToolRun run = run_semmap({"places", dir + "/a.pcd", "--delta", delta, "--out", dir + "/out"}, dir);
    EXPECT_EQ(run.exit_code, 2) << delta;
    EXPECT_NE(run.err.find("--delta: must be a finite number > 0"), std::string::npos) << delta << ": " << run.err;
  }

  std::filesystem::create_directories(dir + "/none");
  ToolRun run = run_semmap({"places", "--scans", dir + "/none", "--delta", "0.1", "--out", dir + "/out"}, dir);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("no scans"), std::string::npos) << run.err;

  // One scan and an empty one: each its own category, the empty one noted.
  run = run_semmap({"places", dir + "/a.pcd", dir + "/empty.pcd", "--delta", "0.1", "--out", dir + "/out"}, dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.err.find("empty.pcd: 0 points give no NDT cell"), std::string::npos) << run.err;
  EXPECT_EQ(category_count(dir + "/out/places.json"), 2) << run.out;

  // The same scan twice: one category at any delta.
  run = run_semmap({"places", dir + "/a.pcd", dir + "/a.pcd", "--delta", "1e-9", "--out", dir + "/out"}, dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(category_count(dir + "/out/places.json"), 1) << run.out;

  run = run_semmap({"places", dir + "/a.pcd", "--delta", "0.1", "--out", dir + "/out", "--map", dir + "/map.yaml"}, dir);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("--map: draws under positions.png, which needs --poses"), std::string::npos) << run.err;

  // Poses and labels go by the scan's number: a scan named otherwise is refused by name.
  write_file(dir + "/poses.tum", "0 0 0 0 0 0 0 1\n");
  run = run_semmap({"places", dir + "/a.pcd", "--delta", "0.1", "--out", dir + "/out", "--poses", dir + "/poses.tum"}, dir);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("a.pcd: --poses needs scans named by their sequence number"), std::string::npos) << run.err;

  write_pcd(dir + "/000000.pcd", scene(true, 0));
  const auto labels_error = [&](const std::string& csv) {
    write_file(dir + "/labels.csv", csv);
    const ToolRun r = run_semmap({"places", dir + "/000000.pcd", "--delta", "0.1", "--out", dir + "/out", "--labels", dir + "/labels.csv"}, dir);
    EXPECT_EQ(r.exit_code, 2) << csv;
    return r.err;
  };
  EXPECT_NE(labels_error("stamp_ns,aisle\n1,in\n").find("labels.csv:1: the header has no \"seq\" column"), std::string::npos);
  EXPECT_NE(labels_error("seq,aisle\n-1,in\n").find("labels.csv:2: seq \"-1\" is not a whole number >= 0"), std::string::npos);
  EXPECT_NE(labels_error("seq,aisle\n12abc,in\n").find("labels.csv:2: seq \"12abc\" is not a whole number"), std::string::npos);
  EXPECT_NE(labels_error("seq,aisle\n,in\n").find("labels.csv:2: seq \"\" is not a whole number"), std::string::npos);
  EXPECT_NE(labels_error("seq,aisle\n0,in,\n").find("labels.csv:2: 3 fields, the header has 2"), std::string::npos);
  EXPECT_NE(labels_error("seq,aisle\n0,\n").find("labels.csv:2: aisle is empty"), std::string::npos);
  EXPECT_NE(labels_error("seq,aisle\n0,in\n0,out\n").find("labels.csv:3: seq 0 appears twice"), std::string::npos);

  // CRLF line ends read as LF ones: the column is "aisle", not "aisle\r".
  write_file(dir + "/labels.csv", "seq,aisle\r\n0,in\r\n");
  run = run_semmap({"places", dir + "/000000.pcd", "--delta", "0.1", "--out", dir + "/out", "--labels", dir + "/labels.csv"}, dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("aisle: 1 labels;"), std::string::npos) << run.out;
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace semmap::testing
