// semmap flow as a user runs it: a synthetic two-way corridor in THÖR's CSV, what it says about
// bad input, and THÖR1 and ETH when ../shared/data is there.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>
#include <sstream>

#include "../components/core/tests/corpus.hpp"
#include "process_harness.hpp"
#include "semmap/flow/cliff_map.hpp"

namespace semmap::testing {
namespace {

namespace fs = std::filesystem;

double angle_deg(double a, double b) { return std::abs(std::remainder(a - b, 2.0 * M_PI)) * 180.0 / M_PI; }

// 20 people a minute each way along a 12 x 2 m corridor: 2/3 walk +x, 1/3 walk -x.
std::string corridor_csv() {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> ux(0, 12), uy(0, 2);
  std::normal_distribution<double> noise(0.0, 0.08), speed(1.2, 0.1);
  std::ostringstream out;
  out << "t,id,x,y,speed,heading\n";
  for (int i = 0; i < 4500; ++i) {
    const double heading = (i % 3 == 2 ? M_PI : 0.0) + noise(rng);
    out << 0.1 * i << "," << i / 30 << "," << ux(rng) << "," << uy(rng) << "," << std::max(0.05, speed(rng)) << ","
        << std::remainder(heading, 2 * M_PI) << "\n";
  }
  return out.str();
}

TEST(FlowTool, TwoWayCorridor) {
  const std::string dir = make_temp_dir("flow_tool");
  write_file(dir + "/tracks.csv", corridor_csv());
  const ToolRun run = run_semmap({"flow", dir + "/tracks.csv", "--out", dir + "/out/cliff.csv", "--png", dir + "/arrows.png"}, dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("4500 observations used (4500 moving)"), std::string::npos) << run.out;
  const flow::CliffMap map = flow::read_cliff_csv(dir + "/out/cliff.csv");
  std::size_t inner = 0;
  for (const flow::CliffLocation& l : map.locations) {
    if (l.position_m.x() < 1 || l.position_m.x() > 11 || l.position_m.y() < 0.5 || l.position_m.y() > 1.5) continue;
    ++inner;
    // 2/3 of ~90 samples walk +x: the strongest is east (the share's sd is 0.05, far from 0.5).
    EXPECT_LT(angle_deg(l.strongest()->heading_rad, 0.0), 5.0) << l.position_m.transpose();
    EXPECT_GE(l.components.size(), 2u);
    EXPECT_EQ(l.q, 1.0);
  }
  EXPECT_GE(inner, 40u);  // 21 x 3 lattice nodes inside
  const std::string png = read_file(dir + "/arrows.png");
  ASSERT_GT(png.size(), 8u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
  EXPECT_EQ(read_file(dir + "/out/cliff.csv").rfind(flow::kCliffCsvHeader, 0), std::string::npos);  // no header by default

  const ToolRun with_header = run_semmap({"flow", dir + "/tracks.csv", "--out", dir + "/h.csv", "--header", "--grid", "1", "--radius", "1"}, dir);
  ASSERT_EQ(with_header.exit_code, 0) << with_header.err;
  EXPECT_EQ(read_file(dir + "/h.csv").rfind(flow::kCliffCsvHeader, 0), 0u);
  EXPECT_NE(with_header.out.find("on a 1.00 m grid (radius 1.00 m)"), std::string::npos) << with_header.out;
  fs::remove_all(dir);
}

// A detector's output, no identities: walkers crossing a 12 x 2 m corridor eastwards at 1.2 m/s,
// one every 2 s, seen at 10 Hz with 3 cm of noise. semmap flow tracks them and maps the flow east.
std::string detections_csv(bool simulator_header) {
  std::mt19937 rng(11);
  std::normal_distribution<double> noise(0.0, 0.03);
  std::uniform_real_distribution<double> lane(0.3, 1.7);
  std::ostringstream out;
  if (simulator_header) out << "t,robot_id,x,y,true_positive,person_id\n";
  std::vector<double> lanes;
  for (int w = 0; w < 40; ++w) lanes.push_back(lane(rng));
  for (int k = 0; k < 900; ++k) {
    const double t = 0.1 * k;
    for (int w = 0; w < 40; ++w) {
      const double x = 1.2 * (t - 2.0 * w);
      if (x < 0 || x > 12) continue;
      out << t << (simulator_header ? ",robot1," : ",") << x + noise(rng) << "," << lanes[w] + noise(rng)
          << (simulator_header ? ",1," + std::to_string(w) : "") << "\n";
    }
  }
  return out.str();
}

TEST(FlowTool, DetectionsAreTrackedIntoAFlowMap) {
  const std::string dir = make_temp_dir("flow_tool_detections");
  for (bool header : {false, true}) {
    write_file(dir + "/detections.csv", detections_csv(header));
    const ToolRun run = run_semmap({"flow", dir + "/detections.csv", "--out", dir + "/cliff.csv"}, dir);
    ASSERT_EQ(run.exit_code, 0) << run.err;
    EXPECT_NE(run.out.find("tracked from"), std::string::npos) << run.out;
    EXPECT_NE(run.out.find("of 1 detector in"), std::string::npos) << run.out;
    const flow::CliffMap map = flow::read_cliff_csv(dir + "/cliff.csv");
    std::size_t inner = 0;
    for (const flow::CliffLocation& l : map.locations) {
      if (l.position_m.x() < 2 || l.position_m.x() > 10 || l.position_m.y() < 0.5 || l.position_m.y() > 1.5) continue;
      if (l.components.empty()) continue;
      ++inner;
      EXPECT_LT(angle_deg(l.strongest()->heading_rad, 0.0), 10.0) << l.position_m.transpose();
      EXPECT_NEAR(l.strongest()->speed_mps, 1.2, 0.15) << l.position_m.transpose();
    }
    EXPECT_GE(inner, 20u) << run.out;
  }
  write_file(dir + "/bad_detections.csv", "t,x,y\n0,1,2\n0.1,1\n");
  const ToolRun bad = run_semmap({"flow", dir + "/bad_detections.csv", "--out", dir + "/o.csv"}, dir);
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("bad_detections.csv:3: expected 3 comma-separated values, got 2"), std::string::npos) << bad.err;
  fs::remove_all(dir);
}

TEST(FlowTool, BadInputIsNamed) {
  const std::string dir = make_temp_dir("flow_tool_bad");
  auto flow_err = [&](const std::vector<std::string>& args, int code) {
    std::vector<std::string> all = {"flow"};
    all.insert(all.end(), args.begin(), args.end());
    const ToolRun run = run_semmap(all, dir);
    EXPECT_EQ(run.exit_code, code) << run.err;
    return run.err;
  };
  EXPECT_NE(flow_err({dir + "/missing.csv", "--out", dir + "/o.csv"}, 2).find("missing.csv: cannot open the file"), std::string::npos);
  write_file(dir + "/bad.csv", "t,id,x,y,speed,heading\n0,1,0,0,1,0\n0.1,1,nan,0,1,0\n");
  EXPECT_NE(flow_err({dir + "/bad.csv", "--out", dir + "/o.csv"}, 2).find("bad.csv:3: x is not a finite number"), std::string::npos);
  write_file(dir + "/empty.csv", "t,id,x,y,speed,heading\n");
  EXPECT_NE(flow_err({dir + "/empty.csv", "--out", dir + "/o.csv"}, 2).find("empty.csv: no observations"), std::string::npos);
  write_file(dir + "/one.csv", "0,1,0,0,1,0\n");
  EXPECT_NE(flow_err({dir + "/one.csv", "--out", dir + "/o.csv"}, 1).find("no location has 3 observations"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir + "/o.csv"));
  write_file(dir + "/tracks.dat", "0,1,0,0,1,0\n");
  EXPECT_NE(flow_err({dir + "/tracks.dat", "--out", dir + "/o.csv"}, 2).find("give --format"), std::string::npos);
  EXPECT_NE(flow_err({dir + "/one.csv", "--out", dir + "/o.csv", "--grid", "0"}, 2).find("grid_m must be > 0 (got 0)"), std::string::npos);
  fs::remove_all(dir);
}

// The flow node in a launch: the simulator's people detections (orkla_like: people walk its
// corridors) tracked and fitted; its CLiFF-map written on stop.
TEST(FlowNode, SimulatedPeopleBecomeAFlowMap) {
  const std::string dir = make_temp_dir("flow_node");
  write_file(dir + "/launch.yaml",
             "launch: {run_until_done: [robot1/sim], linger_s: 1.0}\n"
             "robots:\n"
             "  - id: robot1\n"
             "    components:\n"
             "      - name: sim\n"
             "        type: sim\n"
             "        params: {world: " + std::string(SEMMAP_SOURCE_DIR) + "/config/worlds/orkla_like.yaml, robot_index: 0,"
             " real_time_factor: 4, simulation: {duration_s: 40}}\n"
             "      - name: flow\n"
             "        type: flow\n"
             "        params: {period_s: 2, grid_m: 1.0, radius_m: 1.0, out_dir: " + dir + "/out}\n");
  LaunchedProcess launcher({launcher_path(), dir + "/launch.yaml"}, unique_domain_id(), dir + "/launch.log");
  ASSERT_EQ(launcher.wait(std::chrono::seconds(90)), 0) << launcher.log();
  EXPECT_NE(launcher.log().find("robot1/flow: wrote cliff.csv and flow.png"), std::string::npos) << launcher.log();
  const flow::CliffMap map = flow::read_cliff_csv(dir + "/out/cliff.csv");
  EXPECT_GT(map.locations.size(), 20u);
  EXPECT_TRUE(fs::exists(dir + "/out/flow.png"));
  // In its first 40 s the robot sees the flow across the rack ends (x = 25 m, y 3-22 m, both
  // ways at 1.2 m/s): those locations move along y.
  std::size_t corridor = 0, along = 0;
  for (const flow::CliffLocation& l : map.locations) {
    if (std::abs(l.position_m.x() - 25.0) > 1.1 || l.position_m.y() < 4 || l.position_m.y() > 20) continue;
    ++corridor;
    const double h = l.strongest()->heading_rad;
    const double off_axis = std::min(angle_deg(h, M_PI / 2), angle_deg(h, -M_PI / 2));
    along += off_axis < 20.0 && std::abs(l.strongest()->speed_mps - 1.2) < 0.25;
  }
  ASSERT_GT(corridor, 3u) << launcher.log();
  EXPECT_GE(along * 10, corridor * 8) << along << " of " << corridor;
  fs::remove_all(dir);
}

TEST(FlowToolSharedData, Thor1AndEth) {
  SEMMAP_REQUIRE_SHARED_DATA(data);
  const std::string dir = make_temp_dir("flow_tool_real");
  const ToolRun thor = run_semmap({"flow", data + "/pedestrians/thor1/tracks.csv", "--out", dir + "/thor1.csv"}, dir);
  ASSERT_EQ(thor.exit_code, 0) << thor.err;
  const flow::CliffMap map = flow::read_cliff_csv(dir + "/thor1.csv");
  // THÖR1's reference map has 309 locations on the same 0.5 m lattice (lined up differently).
  EXPECT_GT(map.locations.size(), 250u);
  EXPECT_LT(map.locations.size(), 350u);
  const ToolRun eth = run_semmap({"flow", data + "/pedestrians/eth/obsmat.txt", "--out", dir + "/eth.csv", "--grid", "1", "--radius", "1"}, dir);
  ASSERT_EQ(eth.exit_code, 0) << eth.err;
  EXPECT_NE(eth.out.find("(ETH obsmat)"), std::string::npos);
  EXPECT_GT(flow::read_cliff_csv(dir + "/eth.csv").locations.size(), 20u);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace semmap::testing
