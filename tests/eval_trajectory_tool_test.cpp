// semmap eval-trajectory as a user runs it: two tiny TUM files and a tiny CARMEN log written here,
// with numbers computed by hand (the 2 m square of trajectory_metrics_test.cpp); and what it says
// about bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "process_harness.hpp"

namespace semmap::testing {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr double kPi = 3.14159265358979323846;

struct Pose2 {
  double x, y, yaw;
};

// The 2 m square walked anticlockwise from (-1, -1), corners and mid-sides, heading along its side.
std::vector<Pose2> square() {
  return {{-1, -1, 0}, {0, -1, 0}, {1, -1, kPi / 2}, {1, 0, kPi / 2}, {1, 1, kPi}, {0, 1, kPi}, {-1, 1, -kPi / 2},
          {-1, 0, -kPi / 2}};
}

std::string tum_text(const std::vector<Pose2>& poses, double first_stamp_s) {
  std::string text = "# timestamp tx ty tz qx qy qz qw\n";
  char line[160];
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const Pose2& p = poses[i];
    std::snprintf(line, sizeof(line), "%.3f %.12f %.12f 0 0 0 %.12f %.12f\n", first_stamp_s + static_cast<double>(i),
                  p.x, p.y, std::sin(p.yaw / 2), std::cos(p.yaw / 2));
    text += line;
  }
  return text;
}

// The estimate: the square turned by 0.9 rad and shifted by (3, -4), with pose 2 (the corner
// (1, -1)) 0.8 m further out from the centre. After the SE(2) fit that pose is 0.7 m off and the
// seven others 0.1 m: ATE rmse sqrt(0.07), mean 0.175, median 0.1, max 0.7.
std::vector<Pose2> moved_square_with_one_offset() {
  std::vector<Pose2> poses = square();
  poses[2].x += 0.8 / std::sqrt(2.0);
  poses[2].y -= 0.8 / std::sqrt(2.0);
  for (Pose2& p : poses) {
    const double c = std::cos(0.9), s = std::sin(0.9);
    p = {c * p.x - s * p.y + 3.0, s * p.x + c * p.y - 4.0, p.yaw + 0.9};
  }
  return poses;
}

class EvalTrajectoryTool : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = make_temp_dir("eval_trajectory"); }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return dir_ + "/" + name; }
  json eval_json(const std::vector<std::string>& extra) const {
    std::vector<std::string> args = {"eval-trajectory", "--json"};
    args.insert(args.end(), extra.begin(), extra.end());
    const ToolRun run = run_semmap(args, dir_);
    EXPECT_EQ(run.exit_code, 0) << run.err;
    return run.exit_code == 0 ? json::parse(run.out) : json();
  }
  ToolRun expect_refused(const std::vector<std::string>& args) const {
    std::vector<std::string> all = {"eval-trajectory"};
    all.insert(all.end(), args.begin(), args.end());
    ToolRun run = run_semmap(all, dir_);
    EXPECT_EQ(run.exit_code, 2) << run.out << run.err;
    EXPECT_TRUE(run.out.empty()) << run.out;
    return run;
  }
  std::string dir_;
};

TEST_F(EvalTrajectoryTool, TwoTumFilesGiveTheHandComputedNumbers) {
  write_file(path("ref.tum"), tum_text(square(), 100.0));
  write_file(path("est.tum"), tum_text(moved_square_with_one_offset(), 100.0));
  const json j = eval_json({path("est.tum"), "--reference", path("ref.tum")});
  EXPECT_EQ(j.at("estimate").at("poses"), 8);
  EXPECT_EQ(j.at("reference").at("format"), "tum");
  EXPECT_EQ(j.at("matching").at("mode"), "stamp");
  EXPECT_EQ(j.at("matching").at("pairs"), 8);
  EXPECT_EQ(j.at("matching").at("reason"),
            "by stamp (nearest within 1 ms, 8 of 8 estimate poses matched): the stamps increase strictly");
  EXPECT_EQ(j.at("alignment").at("mode"), "se2");
  EXPECT_EQ(j.at("alignment").at("T_reference_estimate").size(), 16u);
  const json& ate = j.at("ate_m");
  EXPECT_EQ(ate.at("count"), 8);
  EXPECT_NEAR(ate.at("rmse").get<double>(), std::sqrt(0.07), 1e-9);
  EXPECT_NEAR(ate.at("mean").get<double>(), 0.175, 1e-9);
  EXPECT_NEAR(ate.at("median").get<double>(), 0.1, 1e-9);
  EXPECT_NEAR(ate.at("max").get<double>(), 0.7, 1e-9);
  // Consecutive pairs: the relative motions into and out of pose 2 are wrong, the others exact.
  EXPECT_EQ(j.at("rpe_consecutive").at("pairs"), 7);
  EXPECT_NEAR(j.at("rpe_consecutive").at("translation_m").at("max").get<double>(), 0.8, 1e-9);
  EXPECT_NEAR(j.at("rpe_consecutive").at("translation_m").at("median").get<double>(), 0.0, 1e-9);
  EXPECT_EQ(j.at("rpe_delta").at("delta_m"), 5.0);
  // 5 m of path: pairs (0, 5), (1, 6), (2, 7); only the one from pose 2 sees its offset.
  EXPECT_EQ(j.at("rpe_delta").at("pairs"), 3);

  const ToolRun human = run_semmap({"eval-trajectory", path("est.tum"), "--reference", path("ref.tum")}, dir_);
  ASSERT_EQ(human.exit_code, 0) << human.err;
  EXPECT_NE(human.out.find("matched by stamp"), std::string::npos) << human.out;
  EXPECT_NE(human.out.find("aligned by SE(2) (yaw + translation): both trajectories are planar"), std::string::npos)
      << human.out;
  EXPECT_NE(human.out.find("ATE m: rmse 0.2646, mean 0.1750, median 0.1000, max 0.7000 (8 poses)"), std::string::npos)
      << human.out;
  EXPECT_NE(human.out.find("RPE consecutive (7 pairs): translation m"), std::string::npos) << human.out;
  EXPECT_NE(human.out.find("RPE 5 m (3 pairs)"), std::string::npos) << human.out;

  // The estimate's stamps half a second late: nothing within 1 ms, but by order it is the same.
  write_file(path("late.tum"), tum_text(moved_square_with_one_offset(), 100.5));
  const json by_order = eval_json({path("late.tum"), "--reference", path("ref.tum"), "--match", "order"});
  EXPECT_EQ(by_order.at("matching").at("mode"), "order");
  EXPECT_NEAR(by_order.at("ate_m").at("rmse").get<double>(), std::sqrt(0.07), 1e-9);
  const json se3 = eval_json({path("est.tum"), "--reference", path("ref.tum"), "--align", "se3", "--delta-m", "2"});
  EXPECT_EQ(se3.at("alignment").at("mode"), "se3");
  EXPECT_NEAR(se3.at("ate_m").at("rmse").get<double>(), std::sqrt(0.07), 1e-9);
  EXPECT_EQ(se3.at("rpe_delta").at("delta_m"), 2.0);
}

TEST_F(EvalTrajectoryTool, ACarmenLogWithZeroStampsIsMatchedByOrder) {
  // orebro-like: every FLASER stamp 0. Two beams a scan (the reader's minimum); the laser poses are
  // the reference.
  std::string log = "# a tiny CARMEN log\nPARAM robot_front_laser_max 50\n";
  char line[256];
  for (const Pose2& p : square()) {
    std::snprintf(line, sizeof(line), "FLASER 2 1.5 2.5 %.12f %.12f %.12f 0 0 0 0 nohost 0\n", p.x, p.y, p.yaw);
    log += line;
  }
  write_file(path("ref.log"), log);
  write_file(path("est.tum"), tum_text(moved_square_with_one_offset(), 0.0));
  const json j = eval_json({path("est.tum"), "--reference", path("ref.log")});
  EXPECT_EQ(j.at("reference").at("format"), "carmen");
  EXPECT_EQ(j.at("reference").at("poses"), 8);
  EXPECT_EQ(j.at("matching").at("mode"), "order");
  EXPECT_EQ(j.at("matching").at("reason"),
            "by order (pose i with pose i, 8 pairs): the reference's stamps cannot be trusted (all 8 stamps are 0) and "
            "both have 8 poses");
  EXPECT_NEAR(j.at("ate_m").at("rmse").get<double>(), std::sqrt(0.07), 1e-9);
  EXPECT_NEAR(j.at("ate_m").at("max").get<double>(), 0.7, 1e-9);

  const ToolRun human = run_semmap({"eval-trajectory", path("est.tum"), "--reference", path("ref.log")}, dir_);
  ASSERT_EQ(human.exit_code, 0) << human.err;
  EXPECT_NE(human.out.find("8 poses (the log's FLASER laser poses)"), std::string::npos) << human.out;
  EXPECT_NE(human.out.find("matched by order (pose i with pose i, 8 pairs): the reference's stamps cannot be trusted"),
            std::string::npos)
      << human.out;
}

TEST_F(EvalTrajectoryTool, BadInputIsNamedAndExitsTwo) {
  write_file(path("ref.tum"), tum_text(square(), 0.0));
  write_file(path("bad.tum"), "0 0 0 0 0 0 0 1\n1 1 0 0 0 0 0 1\n2 2 0 zero 0 0 0 1\n");
  ToolRun run = expect_refused({path("bad.tum"), "--reference", path("ref.tum")});
  EXPECT_NE(run.err.find("semmap eval-trajectory: " + path("bad.tum") + ":3:"), std::string::npos) << run.err;

  write_file(path("bad.log"), "FLASER 2 1 1 0 0 0 0 0 0 0 nohost\n");  // one field short
  run = expect_refused({path("ref.tum"), "--reference", path("bad.log")});
  EXPECT_NE(run.err.find(path("bad.log") + ":1:"), std::string::npos) << run.err;

  write_file(path("empty.log"), "PARAM robot_front_laser_max 50\n");
  run = expect_refused({path("ref.tum"), "--reference", path("empty.log")});
  EXPECT_NE(run.err.find(path("empty.log") + ": no FLASER scans"), std::string::npos) << run.err;

  std::vector<Pose2> seven = square();
  seven.pop_back();
  write_file(path("seven.tum"), tum_text(seven, 0.0));
  run = expect_refused({path("seven.tum"), "--reference", path("ref.tum"), "--match", "order"});
  EXPECT_NE(run.err.find("matching by order needs as many estimate as reference poses (7 estimate and 8 reference "
                         "poses)"),
            std::string::npos)
      << run.err;
  write_file(path("late.tum"), tum_text(seven, 0.5));
  run = expect_refused({path("late.tum"), "--reference", path("ref.tum")});
  EXPECT_NE(run.err.find("needs at least 2 matched poses (found 0)"), std::string::npos) << run.err;

  run = expect_refused({path("ref.tum"), "--reference", path("ref.tum"), "--delta-m", "0"});
  EXPECT_NE(run.err.find("--delta-m: must be > 0"), std::string::npos) << run.err;
  run = expect_refused({path("ref.tum"), "--reference", path("ref.tum"), "--align", "sim3"});
  run = expect_refused({path("ref.tum"), "--reference", path("missing.tum")});
  EXPECT_NE(run.err.find(path("missing.tum")), std::string::npos) << run.err;
}

}  // namespace
}  // namespace semmap::testing
