// semmap eval-shelves as a user runs it: on the simulator's pick-slot ground truth, against itself
// and against a damaged copy with a known score; and what it says about bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "process_harness.hpp"

namespace semmap::testing {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr std::size_t kOrklaProductionSlots = 105;

// 1 s of the Orkla-like world: only its ground truth matters here; shared by the tests.
const std::string& simulated_truth() {
  static const std::string dir = [] {
    const std::string d = make_temp_dir("shelves_tool");
    const std::string world = std::string(SEMMAP_SOURCE_DIR) + "/config/worlds/orkla_like.yaml";
    const ToolRun sim = run_semmap({"simulate", "--world", world, "--out", d + "/sim", "--duration", "1"}, d);
    EXPECT_EQ(sim.exit_code, 0) << sim.err;
    return d;
  }();
  return dir;
}

std::string truth_path() { return simulated_truth() + "/sim/ground_truth/pick_slots.json"; }

json eval_json(const std::vector<std::string>& extra) {
  std::vector<std::string> args = {"eval-shelves", "--json"};
  args.insert(args.end(), extra.begin(), extra.end());
  const ToolRun run = run_semmap(args, simulated_truth());
  EXPECT_EQ(run.exit_code, 0) << run.err;
  return run.exit_code == 0 ? json::parse(run.out) : json();
}

TEST(ShelvesTool, TruthAgainstItselfIsPerfect) {
  const json truth = json::parse(read_file(truth_path()));
  std::size_t production = 0;
  for (const json& s : truth.at("pick_slots")) production += s.at("in_production").get<bool>();
  ASSERT_EQ(production, kOrklaProductionSlots);
  const std::size_t unused = truth.at("pick_slots").size() - production;

  const json r = eval_json({"--detected", truth_path(), "--truth", truth_path()});
  EXPECT_EQ(r.at("true_positives"), kOrklaProductionSlots) << r.dump();
  EXPECT_EQ(r.at("false_positives"), 0);
  EXPECT_EQ(r.at("false_negatives"), 0);
  EXPECT_EQ(r.at("ignored"), unused);  // detections on racks not in production are don't care
  EXPECT_EQ(r.at("precision"), 1.0);
  EXPECT_EQ(r.at("recall"), 1.0);
  EXPECT_EQ(r.at("f1"), 1.0);
  EXPECT_EQ(r.at("max_distance_m"), 0.4);
  EXPECT_EQ(r.at("unmatched_detected"), json::array());
  EXPECT_EQ(r.at("unmatched_truth"), json::array());

  const json all = eval_json({"--detected", truth_path(), "--truth", truth_path(), "--all-slots"});
  EXPECT_EQ(all.at("true_positives"), truth.at("pick_slots").size());
  EXPECT_EQ(all.at("ignored"), 0);

  const ToolRun human = run_semmap({"eval-shelves", "--detected", truth_path(), "--truth", truth_path()}, simulated_truth());
  ASSERT_EQ(human.exit_code, 0) << human.err;
  EXPECT_EQ(human.out, "precision 1.000, recall 1.000, F1 1.000 (TP 105, FP 0, FN 0, ignored " + std::to_string(unused) +
                           "; match within 0.4 m)\n");
}

TEST(ShelvesTool, ADamagedCopyScoresWhatItsDamageImplies) {
  json slots = json::parse(read_file(truth_path()));
  json& list = slots.at("pick_slots");
  std::vector<std::size_t> production;
  for (std::size_t i = 0; i < list.size(); ++i) {
    if (list[i].at("in_production").get<bool>()) production.push_back(i);
  }
  ASSERT_GE(production.size(), 20u);
  // Move two production slots 1 m out into the aisle (perpendicular to the rack, away from its
  // inside: "left" slots lie to the rack's left, so further left), where no slot is within 0.4 m.
  std::vector<std::string> moved, removed;
  for (std::size_t i : {production[4], production[11]}) {
    json& s = list[i];
    const double yaw = s.at("yaw").get<double>(), sign = s.at("side") == "left" ? 1.0 : -1.0;
    const double x = s.at("x").get<double>() - sign * std::sin(yaw), y = s.at("y").get<double>() + sign * std::cos(yaw);
    for (const json& t : list) {
      ASSERT_GT(std::hypot(t.at("x").get<double>() - x, t.at("y").get<double>() - y), 0.4) << t.at("id");
    }
    s["x"] = x;
    s["y"] = y;
    moved.push_back(s.at("id"));
  }
  // Remove three others (from the back, so the indices above stay valid).
  for (std::size_t i : {production[17], production[9], production[0]}) {
    removed.push_back(list[i].at("id"));
    list.erase(list.begin() + static_cast<std::ptrdiff_t>(i));
  }
  const std::string detected = simulated_truth() + "/damaged.json";
  write_file(detected, slots.dump(1));

  const json r = eval_json({"--detected", detected, "--truth", truth_path()});
  // 105 production slots: 3 removed and 2 moved are missed (FN 5), the 2 moved ones match
  // nothing (FP 2), the other 100 are found.
  EXPECT_EQ(r.at("true_positives"), 100) << r.dump();
  EXPECT_EQ(r.at("false_positives"), 2);
  EXPECT_EQ(r.at("false_negatives"), 5);
  EXPECT_DOUBLE_EQ(r.at("precision").get<double>(), 100.0 / 102.0);
  EXPECT_DOUBLE_EQ(r.at("recall").get<double>(), 100.0 / 105.0);
  EXPECT_DOUBLE_EQ(r.at("f1").get<double>(), 200.0 / 207.0);
  std::vector<std::string> fp = r.at("unmatched_detected"), fn = r.at("unmatched_truth");
  std::vector<std::string> expected_fn = moved;
  expected_fn.insert(expected_fn.end(), removed.begin(), removed.end());
  std::sort(fp.begin(), fp.end());
  std::sort(fn.begin(), fn.end());
  std::sort(moved.begin(), moved.end());
  std::sort(expected_fn.begin(), expected_fn.end());
  EXPECT_EQ(fp, moved);
  EXPECT_EQ(fn, expected_fn);

  // A radius that reaches 1 m takes the moved ones back.
  const json wide = eval_json({"--detected", detected, "--truth", truth_path(), "--max-distance", "1.01"});
  EXPECT_EQ(wide.at("true_positives"), 102) << wide.dump();
  EXPECT_EQ(wide.at("max_distance_m"), 1.01);

  // The human summary names the unmatched slots.
  const ToolRun human = run_semmap({"eval-shelves", "--detected", detected, "--truth", truth_path()}, simulated_truth());
  ASSERT_EQ(human.exit_code, 0) << human.err;
  EXPECT_EQ(human.out.rfind("precision 0.980, recall 0.952, F1 0.966 (TP 100, FP 2, FN 5, ignored ", 0), 0u) << human.out;
  for (const std::string& id : expected_fn) EXPECT_NE(human.out.find(" " + id + " at ("), std::string::npos) << id;
}

TEST(ShelvesTool, BadInputIsNamedAndExitsTwo) {
  const std::string& dir = simulated_truth();
  ToolRun run = run_semmap({"eval-shelves", "--detected", dir + "/missing.json", "--truth", truth_path()}, dir);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find(dir + "/missing.json: cannot open the file"), std::string::npos) << run.err;

  write_file(dir + "/broken.json", "{\"frame\": \"map\", \"pick_slots\": [");
  run = run_semmap({"eval-shelves", "--detected", truth_path(), "--truth", dir + "/broken.json"}, dir);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find(dir + "/broken.json: not valid JSON"), std::string::npos) << run.err;

  json slots = json::parse(read_file(truth_path()));
  slots.at("pick_slots").at(3).erase("y");
  write_file(dir + "/no_y.json", slots.dump());
  run = run_semmap({"eval-shelves", "--detected", dir + "/no_y.json", "--truth", truth_path(), "--json"}, dir);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(run.out, "");
  EXPECT_NE(run.err.find(dir + "/no_y.json: pick_slots[3].y: missing key"), std::string::npos) << run.err;

  slots = json::parse(read_file(truth_path()));
  slots["frame"] = "odom";
  write_file(dir + "/odom.json", slots.dump());
  run = run_semmap({"eval-shelves", "--detected", dir + "/odom.json", "--truth", truth_path()}, dir);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find(dir + "/odom.json: frame: must be \"map\""), std::string::npos) << run.err;

  run = run_semmap({"eval-shelves", "--detected", truth_path(), "--truth", truth_path(), "--max-distance", "0"}, dir);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("--max-distance: must be > 0"), std::string::npos) << run.err;

  run = run_semmap({"eval-shelves", "--detected", truth_path()}, dir);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("--truth"), std::string::npos) << run.err;
}

}  // namespace
}  // namespace semmap::testing

namespace semmap::testing {
namespace {

// semmap shelves as a user runs it: a cloud and a site profile in, pick-slot JSON + GeoJSON + PNG out.
TEST(ShelvesTool, WritesSlotsGeoJsonAndOverlayAndAppliesEdits) {
  const std::string dir = make_temp_dir("shelves_detect");
  const std::string world = std::string(SEMMAP_SOURCE_DIR) + "/config/worlds/orkla_like.yaml";
  const std::string site = std::string(SEMMAP_SOURCE_DIR) + "/config/sites/orkla.yaml";
  ASSERT_EQ(run_semmap({"simulate", "--world", world, "--out", dir + "/sim", "--duration", "30"}, dir).exit_code, 0);
  const ToolRun run = run_semmap({"shelves", dir + "/sim/robot1/true_map.pcd", "--site", site, "--out",
                                  dir + "/out/slots.json", "--png", dir + "/out/overlay.png"}, dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const json slots = json::parse(read_file(dir + "/out/slots.json"));
  const json geo = json::parse(read_file(dir + "/out/slots.geojson"));
  ASSERT_GT(slots.at("pick_slots").size(), 0u) << run.out;
  EXPECT_EQ(geo.at("features").size(), slots.at("pick_slots").size());
  EXPECT_GT(fs::file_size(dir + "/out/overlay.png"), 1000u);

  // Staff remove the first slot by id, one by place, add one, and one edit is stale.
  const json first = slots.at("pick_slots").at(0), second = slots.at("pick_slots").at(1);
  write_file(dir + "/edits.yaml", "remove:\n  - {id: " + first.at("id").get<std::string>() + "}\n  - {x_m: " +
                                      std::to_string(second.at("x").get<double>() + 0.1) + ", y_m: " +
                                      std::to_string(second.at("y").get<double>()) + "}\n  - {id: no-such-slot}\n" +
                                      "add:\n  - {id: dock-1, x_m: 30, y_m: 4, yaw_deg: 90}\n");
  const ToolRun edited = run_semmap({"shelves", dir + "/sim/robot1/true_map.pcd", "--site", site, "--out",
                                     dir + "/out/edited.json", "--edits", dir + "/edits.yaml"}, dir);
  ASSERT_EQ(edited.exit_code, 0) << edited.err;
  EXPECT_NE(edited.out.find("2 removed, 1 added"), std::string::npos) << edited.out;
  EXPECT_NE(edited.err.find("no-such-slot"), std::string::npos) << edited.err;
  const json after = json::parse(read_file(dir + "/out/edited.json"));
  EXPECT_EQ(after.at("pick_slots").size(), slots.at("pick_slots").size() - 1);
}

TEST(ShelvesTool, ACloudWithoutFloorGivesAnEmptyValidResultAndSaysWhy) {
  const std::string dir = make_temp_dir("shelves_nofloor");
  // A vertical wall of points and two NaN points: no floor to measure heights from.
  std::string pcd = "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n";
  std::string body;
  std::size_t n = 0;
  for (int i = 0; i < 50; ++i) {
    for (int k = 0; k < 30; ++k, ++n) body += std::to_string(0.1 * i) + " 2.0 " + std::to_string(0.1 * k) + "\n";
  }
  body += "nan 1 1\n1 nan 1\n";
  n += 2;
  pcd += "WIDTH " + std::to_string(n) + "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " + std::to_string(n) + "\nDATA ascii\n" + body;
  write_file(dir + "/wall.pcd", pcd);
  const ToolRun run = run_semmap({"shelves", dir + "/wall.pcd", "--site", std::string(SEMMAP_SOURCE_DIR) + "/config/sites/coop.yaml",
                                  "--out", dir + "/slots.json"}, dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.err.find("2 points with NaN"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("no floor found"), std::string::npos) << run.err;
  EXPECT_EQ(json::parse(read_file(dir + "/slots.json")).at("pick_slots"), json::array());
}

TEST(ShelvesTool, RefusesASiteProfileWithANegativeWidthNamingTheKey) {
  const std::string dir = make_temp_dir("shelves_badsite");
  write_file(dir + "/site.yaml", "name: x\npallet: {along_m: -0.8, depth_m: 1.2}\n");
  write_file(dir + "/empty.pcd", "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
                                 "WIDTH 0\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 0\nDATA ascii\n");
  const ToolRun run = run_semmap({"shelves", dir + "/empty.pcd", "--site", dir + "/site.yaml", "--out", dir + "/s.json"}, dir);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("site.yaml"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("along_m"), std::string::npos) << run.err;
  EXPECT_FALSE(fs::exists(dir + "/s.json"));
}

}  // namespace
}  // namespace semmap::testing
