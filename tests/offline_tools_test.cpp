// The offline `semmap register`, `semmap optimize` and `semmap map` tools, run as processes: their JSON output,
// their accuracy on inputs with a known answer, and exit code 2 with the file named for bad input.
#include <signal.h>
#include <sys/wait.h>
#include <fcntl.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "../components/core/tests/corpus.hpp"
#include "process_harness.hpp"
#include "semmap/core/carmen.hpp"
#include "semmap/core/g2o.hpp"
#include "semmap/core/pcd.hpp"
#include "semmap/core/synthetic_scans.hpp"
#include "semmap/core/tum.hpp"

namespace semmap::testing {
namespace {

namespace fs = std::filesystem;
constexpr double kPi = 3.14159265358979323846;

double rotation_deg(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return Eigen::AngleAxisd(a.transpose() * b).angle() * 180.0 / kPi;
}

Eigen::Isometry3d matrix_of(const nlohmann::json& j) {
  Eigen::Matrix4d m;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m(r, c) = j.at(static_cast<std::size_t>(4 * r + c)).get<double>();
  return Eigen::Isometry3d(m);
}

// ---------------------------------------------------------------------------------------------
// semmap register

TEST(OfflineToolsRegister, FindsTheKnownMotionBetweenTwoSyntheticScans) {
  const std::string dir = make_temp_dir("register_synth");
  SyntheticScanOptions o;
  o.scan_count = 6;
  const SyntheticSequence seq = make_synthetic_sequence(o);
  // Scan 5 is 0.5 m further along x and turned 0.1 rad (5.7 deg) more than scan 0.
  write_pcd(dir + "/source.pcd", seq.scans[5]);
  write_pcd(dir + "/target.pcd", seq.scans[0]);
  const Eigen::Isometry3d truth = seq.T_map_sensor[0].T_frame_body.inverse() * seq.T_map_sensor[5].T_frame_body;

  const ToolRun run = run_semmap({"register", dir + "/source.pcd", dir + "/target.pcd", "--json"}, dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json j = nlohmann::json::parse(run.out);  // throws (fails the test) unless one JSON value
  ASSERT_TRUE(j.is_object());
  ASSERT_EQ(j.at("T_target_source").size(), 16u);
  const Eigen::Isometry3d T = matrix_of(j.at("T_target_source"));
  // The scans are exact ray casts of a room with pillars. With the default 0.2 m voxel filter the
  // result is off by about 1 cm (z) and 0.3 deg (roll/pitch; measured 2026-12-14): the filtered
  // sparse rings tilt the fine cells slightly. 5 cm / 0.5 deg is the acceptance of the real pair.
  EXPECT_LT((T.translation() - truth.translation()).norm(), 0.05) << T.matrix();
  EXPECT_LT(rotation_deg(T.linear(), truth.linear()), 0.5) << T.matrix();
  EXPECT_NEAR(T.matrix()(3, 3), 1.0, 0.0);
  EXPECT_TRUE(j.at("converged").get<bool>());
  EXPECT_GT(j.at("iterations").get<int>(), 0);
  EXPECT_GT(j.at("score").get<double>(), 0.0);
  EXPECT_GT(j.at("time_ms").get<double>(), 0.0);

  // The human form: four matrix rows, then the summary line.
  const ToolRun human = run_semmap({"register", dir + "/source.pcd", dir + "/target.pcd"}, dir);
  ASSERT_EQ(human.exit_code, 0) << human.err;
  EXPECT_NE(human.out.find("converged yes, "), std::string::npos) << human.out;
  EXPECT_NE(human.out.find(" iterations, score "), std::string::npos) << human.out;
  EXPECT_NE(human.out.find(" ms\n"), std::string::npos) << human.out;
  EXPECT_NE(human.out.find("translation "), std::string::npos) << human.out;

  // --resolutions takes one comma-separated word, so the positionals may follow it.
  const ToolRun two_levels =
      run_semmap({"register", "--resolutions", "1,0.5", dir + "/source.pcd", dir + "/target.pcd", "--json"}, dir);
  ASSERT_EQ(two_levels.exit_code, 0) << two_levels.err;
  const Eigen::Isometry3d T2 = matrix_of(nlohmann::json::parse(two_levels.out).at("T_target_source"));
  EXPECT_LT((T2.translation() - truth.translation()).norm(), 0.05) << T2.matrix();
  const ToolRun bad_levels = run_semmap({"register", dir + "/source.pcd", dir + "/target.pcd", "--resolutions", "1,-1"}, dir);
  EXPECT_EQ(bad_levels.exit_code, 2);
  EXPECT_NE(bad_levels.err.find("--resolutions: must be > 0"), std::string::npos) << bad_levels.err;

  // An initial guess (degrees) from the other side of the truth leads to the same answer.
  const ToolRun guided = run_semmap({"register", dir + "/source.pcd", dir + "/target.pcd", "--json", "--init", "0.8",
                                     "0.1", "0", "0", "0", "10"},
                                    dir);
  ASSERT_EQ(guided.exit_code, 0) << guided.err;
  const Eigen::Isometry3d Tg = matrix_of(nlohmann::json::parse(guided.out).at("T_target_source"));
  EXPECT_LT((Tg.translation() - truth.translation()).norm(), 0.05) << Tg.matrix();
  EXPECT_LT(rotation_deg(Tg.linear(), truth.linear()), 0.5) << Tg.matrix();
  fs::remove_all(dir);
}

TEST(OfflineToolsRegister, EmptyAndAllNanCloudsAreRejectedNamingTheFile) {
  const std::string dir = make_temp_dir("register_empty");
  SyntheticScanOptions o;
  o.scan_count = 1;
  write_pcd(dir + "/good.pcd", make_synthetic_sequence(o).scans[0]);
  write_pcd(dir + "/empty.pcd", PointCloud{});
  PointCloud nan;
  nan.points.assign(100, Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN()));
  write_pcd(dir + "/nan.pcd", nan);

  for (const std::string bad : {"empty.pcd", "nan.pcd"}) {
    SCOPED_TRACE(bad);
    const ToolRun as_source = run_semmap({"register", dir + "/" + bad, dir + "/good.pcd"}, dir);
    EXPECT_EQ(as_source.exit_code, 2) << as_source.out << as_source.err;
    EXPECT_NE(as_source.err.find(dir + "/" + bad + ": the source cloud has no"), std::string::npos) << as_source.err;
    const ToolRun as_target = run_semmap({"register", dir + "/good.pcd", dir + "/" + bad, "--json"}, dir);
    EXPECT_EQ(as_target.exit_code, 2) << as_target.out << as_target.err;
    EXPECT_NE(as_target.err.find(dir + "/" + bad + ": the target cloud has no"), std::string::npos) << as_target.err;
    EXPECT_TRUE(as_target.out.empty()) << as_target.out;
  }
  fs::remove_all(dir);
}

TEST(OfflineToolsRegister, TooFewPointsForAnyCellIsNotConvergedNotACrash) {
  const std::string dir = make_temp_dir("register_sparse");
  PointCloud few;
  few.points = {{1, 0, 0}, {0, 1, 0}, {5, 5, 0}};  // fewer than min_points_per_cell in every cell
  write_pcd(dir + "/few.pcd", few);
  const ToolRun run = run_semmap({"register", dir + "/few.pcd", dir + "/few.pcd", "--json"}, dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json j = nlohmann::json::parse(run.out);
  EXPECT_FALSE(j.at("converged").get<bool>());
  EXPECT_EQ(j.at("iterations").get<int>(), 0);
  EXPECT_TRUE(matrix_of(j.at("T_target_source")).isApprox(Eigen::Isometry3d::Identity()));
  fs::remove_all(dir);
}

TEST(OfflineToolsRegister, UnknownExtensionAndUnreadableFileExitWithTwo) {
  const std::string dir = make_temp_dir("register_ext");
  SyntheticScanOptions o;
  o.scan_count = 1;
  write_pcd(dir + "/good.pcd", make_synthetic_sequence(o).scans[0]);
  write_file(dir + "/cloud.xyz", "1 2 3\n");
  const ToolRun ext = run_semmap({"register", dir + "/cloud.xyz", dir + "/good.pcd"}, dir);
  EXPECT_EQ(ext.exit_code, 2);
  EXPECT_NE(ext.err.find(dir + "/cloud.xyz: unknown point cloud kind"), std::string::npos) << ext.err;

  write_file(dir + "/broken.pcd", "VERSION 0.7\nFIELDS x y z\n");
  const ToolRun broken = run_semmap({"register", dir + "/good.pcd", dir + "/broken.pcd"}, dir);
  EXPECT_EQ(broken.exit_code, 2);
  EXPECT_NE(broken.err.find(dir + "/broken.pcd"), std::string::npos) << broken.err;

  const ToolRun init = run_semmap({"register", dir + "/good.pcd", dir + "/good.pcd", "--init", "1", "2"}, dir);
  EXPECT_EQ(init.exit_code, 2) << init.err;
  fs::remove_all(dir);
}

// ---------------------------------------------------------------------------------------------
// semmap optimize

struct Pose2 {
  double x, y, th;
};

Pose2 compose(const Pose2& a, const Pose2& b) {
  return {a.x + std::cos(a.th) * b.x - std::sin(a.th) * b.y, a.y + std::sin(a.th) * b.x + std::cos(a.th) * b.y,
          a.th + b.th};
}
Pose2 between(const Pose2& a, const Pose2& b) {
  const double dx = b.x - a.x, dy = b.y - a.y;
  return {std::cos(a.th) * dx + std::sin(a.th) * dy, -std::sin(a.th) * dx + std::cos(a.th) * dy,
          std::atan2(std::sin(b.th - a.th), std::cos(b.th - a.th))};
}
double angle_diff(double a, double b) { return std::abs(std::atan2(std::sin(a - b), std::cos(a - b))); }

// An octagon loop of 8 poses (1 m sides, 45 deg turns): odometry with noise (sigma 1 cm, 0.005 rad;
// information 1e4, 1e4, 4e4) and one exact loop closure 7 -> 0. VERTEX lines hold dead reckoning,
// except for vertices 3 and 5, which have none.
struct Graph2 {
  std::vector<Pose2> truth;
  std::string text;
};

Graph2 octagon_graph() {
  Graph2 g;
  Pose2 p{0, 0, 0};
  for (int i = 0; i < 8; ++i) {
    g.truth.push_back(p);
    p = compose(p, {1.0, 0.0, kPi / 4});
  }
  std::mt19937 rng(7);
  std::normal_distribution<double> nt(0.0, 0.01), nr(0.0, 0.005);
  std::ostringstream edges, vertices;
  edges.precision(17);
  vertices.precision(17);
  Pose2 dead = g.truth[0];
  vertices << "VERTEX_SE2 0 0 0 0\n";
  for (int i = 0; i + 1 < 8; ++i) {
    Pose2 m = between(g.truth[static_cast<std::size_t>(i)], g.truth[static_cast<std::size_t>(i + 1)]);
    m.x += nt(rng);
    m.y += nt(rng);
    m.th += nr(rng);
    edges << "EDGE_SE2 " << i << " " << i + 1 << " " << m.x << " " << m.y << " " << m.th
          << " 10000 0 0 10000 0 40000\n";
    dead = compose(dead, m);
    if (i + 1 != 3 && i + 1 != 5) vertices << "VERTEX_SE2 " << i + 1 << " " << dead.x << " " << dead.y << " " << dead.th << "\n";
  }
  const Pose2 lc = between(g.truth[7], g.truth[0]);
  edges << "EDGE_SE2 7 0 " << lc.x << " " << lc.y << " " << lc.th << " 10000 0 0 10000 0 40000\n";
  g.text = "# octagon test graph\n" + vertices.str() + edges.str();
  return g;
}

TEST(OfflineToolsOptimize, Optimises2DLoopWithMissingVertexLines) {
  const std::string dir = make_temp_dir("optimize_2d");
  const Graph2 g = octagon_graph();
  write_file(dir + "/in.g2o", g.text);
  for (const std::string init : {"chordal", "as-given", "spanning-tree"}) {
    SCOPED_TRACE(init);
    const ToolRun run = run_semmap({"optimize", dir + "/in.g2o", "--out", dir + "/out.g2o", "--json", "--init", init}, dir);
    ASSERT_EQ(run.exit_code, 0) << run.err;
    EXPECT_NE(run.err.find("semmap optimize: 8 vertices, 8 edges (se2), " + init + " initialisation"), std::string::npos)
        << run.err;
    const nlohmann::json j = nlohmann::json::parse(run.out);
    EXPECT_EQ(j.at("vertices").get<int>(), 8);
    EXPECT_EQ(j.at("edges").get<int>(), 8);
    EXPECT_EQ(j.at("kind").get<std::string>(), "se2");
    // After a chordal start the chi2 stage is skipped (its costs are null); otherwise it lowers chi2.
    EXPECT_EQ(j.at("chi2_stage_ran").get<bool>(), init != "chordal");
    if (init != "chordal") {
      EXPECT_LT(j.at("final_cost").get<double>(), j.at("initial_cost").get<double>());
    } else {
      EXPECT_TRUE(j.at("final_cost").is_null());
    }
    EXPECT_LE(j.at("final_se_sync").get<double>(), j.at("initial_se_sync").get<double>());
    EXPECT_TRUE(j.at("converged").get<bool>());
    EXPECT_GT(j.at("iterations").get<int>(), 0);
    EXPECT_GE(j.at("init_time_ms").get<double>(), 0.0);
    EXPECT_GT(j.at("time_ms").get<double>(), 0.0);
    EXPECT_FALSE(fs::exists(dir + "/out.g2o.tmp"));

    const PoseGraph out = read_g2o(dir + "/out.g2o");
    ASSERT_EQ(out.vertices.size(), 8u);
    EXPECT_EQ(out.edges.size(), 8u);
    for (const PoseGraph::Vertex& v : out.vertices) {
      SCOPED_TRACE(v.id);
      EXPECT_TRUE(v.has_estimate);  // vertices 3 and 5 got an estimate too
      const Pose2& t = g.truth[static_cast<std::size_t>(v.id)];
      const Eigen::Vector3d p = v.T_world_vertex.translation();
      const Eigen::Matrix3d r = v.T_world_vertex.linear();
      // 7 odometry steps of 1 cm / 0.005 rad noise, closed by an exact loop: a few cm at most.
      EXPECT_LT(std::hypot(p.x() - t.x, p.y() - t.y), 0.05);
      EXPECT_LT(angle_diff(std::atan2(r(1, 0), r(0, 0)), t.th), 0.02);
    }
  }
  fs::remove_all(dir);
}

TEST(OfflineToolsOptimize, HumanOutputNamesBothCosts) {
  const std::string dir = make_temp_dir("optimize_human");
  write_file(dir + "/in.g2o", octagon_graph().text);
  const ToolRun run = run_semmap({"optimize", dir + "/in.g2o", "--out", dir + "/out.g2o", "--robust"}, dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("8 vertices, 8 edges (2D)"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("chi2 stage skipped (after a chordal start"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("SE-Sync objective f: initial "), std::string::npos) << run.out;
  EXPECT_TRUE(fs::exists(dir + "/out.g2o"));
  const ToolRun as_given =
      run_semmap({"optimize", dir + "/in.g2o", "--out", dir + "/out.g2o", "--robust", "--init", "as-given"}, dir);
  ASSERT_EQ(as_given.exit_code, 0) << as_given.err;
  EXPECT_NE(as_given.out.find("chi2 cost (1/2 sum e^T I e, g2o's error, Huber on loop closures): initial "),
            std::string::npos) << as_given.out;
  EXPECT_NE(as_given.out.find(", after the chi2 stage "), std::string::npos) << as_given.out;
  fs::remove_all(dir);
}

TEST(OfflineToolsOptimize, CubicleLikeInformationIsReadWithOneWarningOnStderr) {
  // Two edges whose 6x6 information is indefinite (I11 = I44 = 10, cross term I14 = 20) while the
  // translation and rotation blocks are PSD: optimised as SE-Sync reads them; optimize and info say so.
  const std::string dir = make_temp_dir("optimize_cubicle");
  const std::string rest = " 0 0 10 0 0 0 0 10 0 0 0 10 0 0 10 0 10\n";
  write_file(dir + "/in.g2o", "VERTEX_SE3:QUAT 0 0 0 0 0 0 0 1\nVERTEX_SE3:QUAT 1 1.1 0 0 0 0 0 1\n"
                              "VERTEX_SE3:QUAT 2 1 0.9 0 0 0 0 1\nFIX 0\n"
                              "EDGE_SE3:QUAT 0 1 1 0 0 0 0 0 1 10 0 0 20" + rest +
                              "EDGE_SE3:QUAT 1 2 0 1 0 0 0 0 1 10 0 0 20" + rest +
                              "EDGE_SE3:QUAT 2 0 -1 -1 0 0 0 0 1 10 0 0 0" + rest);
  const ToolRun run = run_semmap({"optimize", dir + "/in.g2o", "--out", dir + "/out.g2o", "--json"}, dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const std::string warning = "warning: " + dir + "/in.g2o:5: 2 of 3 edges (the first on this line)";
  EXPECT_NE(run.err.find("semmap optimize: " + warning), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("cross terms (I14 .. I36) dropped"), std::string::npos) << run.err;
  EXPECT_LT(nlohmann::json::parse(run.out).at("final_se_sync").get<double>(), 1e-12);
  const ToolRun info = run_semmap({"info", dir + "/in.g2o"}, dir);
  ASSERT_EQ(info.exit_code, 0) << info.err;
  EXPECT_NE(info.err.find("semmap info: " + warning), std::string::npos) << info.err;
  EXPECT_NE(info.out.find("3D pose graph, 3 vertices (1 fixed, 0 without estimate), 3 edges"), std::string::npos)
      << info.out;
  fs::remove_all(dir);
}

TEST(OfflineToolsOptimize, Optimises3DLoop) {
  const std::string dir = make_temp_dir("optimize_3d");
  // Six poses on a rising, turning path; noisy odometry (1 cm, ~0.3 deg), exact loop closure 5 -> 0.
  std::vector<Eigen::Isometry3d> truth;
  for (int i = 0; i < 6; ++i) {
    const double a = 2 * kPi * i / 6;
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() = Eigen::Vector3d(3 * std::cos(a), 3 * std::sin(a), 0.2 * i);
    T.linear() = (Eigen::AngleAxisd(a + kPi / 2, Eigen::Vector3d::UnitZ()) *
                  Eigen::AngleAxisd(0.05 * i, Eigen::Vector3d::UnitX()))
                     .toRotationMatrix();
    truth.push_back(T);
  }
  std::mt19937 rng(11);
  std::normal_distribution<double> nt(0.0, 0.01), nr(0.0, 0.005);
  std::ostringstream s;
  s.precision(17);
  const std::string info = " 10000 0 0 0 0 0 10000 0 0 0 0 10000 0 0 0 40000 0 0 40000 0 40000\n";
  auto quat = [&](const Eigen::Isometry3d& T) {
    const Eigen::Quaterniond q(T.linear());
    std::ostringstream o;
    o.precision(17);
    o << T.translation().x() << " " << T.translation().y() << " " << T.translation().z() << " " << q.x() << " "
      << q.y() << " " << q.z() << " " << q.w();
    return o.str();
  };
  Eigen::Isometry3d dead = truth[0];
  s << "VERTEX_SE3:QUAT 0 " << quat(truth[0]) << "\n";
  std::ostringstream edges;
  for (int i = 0; i + 1 < 6; ++i) {
    Eigen::Isometry3d m = truth[static_cast<std::size_t>(i)].inverse() * truth[static_cast<std::size_t>(i + 1)];
    m.translation() += Eigen::Vector3d(nt(rng), nt(rng), nt(rng));
    m.linear() = m.linear() * Eigen::AngleAxisd(nr(rng), Eigen::Vector3d::UnitZ()).toRotationMatrix() *
                 Eigen::AngleAxisd(nr(rng), Eigen::Vector3d::UnitX()).toRotationMatrix();
    dead = dead * m;
    if (i + 1 != 2) s << "VERTEX_SE3:QUAT " << i + 1 << " " << quat(dead) << "\n";  // vertex 2 has none
    edges << "EDGE_SE3:QUAT " << i << " " << i + 1 << " " << quat(m) << info;
  }
  edges << "EDGE_SE3:QUAT 5 0 " << quat(truth[5].inverse() * truth[0]) << info;
  write_file(dir + "/in.g2o", s.str() + edges.str());

  const ToolRun run = run_semmap({"optimize", dir + "/in.g2o", "--out", dir + "/out.g2o", "--json"}, dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json j = nlohmann::json::parse(run.out);
  EXPECT_EQ(j.at("kind").get<std::string>(), "se3");
  EXPECT_EQ(j.at("vertices").get<int>(), 6);
  EXPECT_EQ(j.at("edges").get<int>(), 6);
  EXPECT_FALSE(j.at("chi2_stage_ran").get<bool>());  // chordal start (the default)
  EXPECT_LT(j.at("final_se_sync").get<double>(), j.at("initial_se_sync").get<double>());
  EXPECT_TRUE(j.at("converged").get<bool>());
  const PoseGraph out = read_g2o(dir + "/out.g2o");
  ASSERT_EQ(out.vertices.size(), 6u);
  for (const PoseGraph::Vertex& v : out.vertices) {
    SCOPED_TRACE(v.id);
    const Eigen::Isometry3d& t = truth[static_cast<std::size_t>(v.id)];
    EXPECT_LT((v.T_world_vertex.translation() - t.translation()).norm(), 0.05);
    EXPECT_LT(rotation_deg(v.T_world_vertex.linear(), t.linear()), 1.0);
  }
  fs::remove_all(dir);
}

class OfflineToolsOptimizeRejects : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = make_temp_dir("optimize_bad"); }
  void TearDown() override { fs::remove_all(dir_); }
  ToolRun optimize(const std::string& text) {
    write_file(dir_ + "/in.g2o", text);
    ToolRun run = run_semmap({"optimize", dir_ + "/in.g2o", "--out", dir_ + "/out.g2o", "--json"}, dir_);
    EXPECT_EQ(run.exit_code, 2) << run.out << run.err;
    EXPECT_NE(run.err.find(dir_ + "/in.g2o"), std::string::npos) << run.err;
    EXPECT_TRUE(run.out.empty()) << run.out;
    EXPECT_FALSE(fs::exists(dir_ + "/out.g2o"));
    EXPECT_FALSE(fs::exists(dir_ + "/out.g2o.tmp"));
    return run;
  }
  std::string dir_;
};

const char* const kTriangle =
    "VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 1 0 0\nVERTEX_SE2 2 1 1 0\n"
    "EDGE_SE2 0 1 1 0 0 1 0 0 1 0 1\nEDGE_SE2 1 2 0 1 0 1 0 0 1 0 1\n";

TEST_F(OfflineToolsOptimizeRejects, FixOfAVertexNoElementNames) {
  // g2o files name vertices by edges alone (manhattan.g2o has no VERTEX line), so an edge cannot
  // name a missing vertex; a FIX line can.
  const ToolRun run = optimize(std::string(kTriangle) + "FIX 42\n");
  EXPECT_NE(run.err.find("in.g2o:6: FIX of vertex 42"), std::string::npos) << run.err;
}

TEST_F(OfflineToolsOptimizeRejects, DisconnectedVertex) {
  const ToolRun run = optimize(std::string(kTriangle) + "VERTEX_SE2 9 5 5 0\n");
  EXPECT_NE(run.err.find("vertex 9 is not connected"), std::string::npos) << run.err;
}

TEST_F(OfflineToolsOptimizeRejects, SingularInformationMatrix) {
  // Positive semi-definite (the reader accepts it) but not definite: the optimiser rejects it.
  const ToolRun run = optimize(std::string(kTriangle) + "EDGE_SE2 0 2 1 1 0 0 0 0 0 0 0\n");
  EXPECT_NE(run.err.find("edge 0 -> 2 has an information matrix that is not positive definite"), std::string::npos)
      << run.err;
}

TEST_F(OfflineToolsOptimizeRejects, IndefiniteInformationMatrix) {
  const ToolRun run = optimize(std::string(kTriangle) + "EDGE_SE2 0 2 1 1 0 -1 0 0 1 0 1\n");
  EXPECT_NE(run.err.find("in.g2o:6:"), std::string::npos) << run.err;
}

TEST_F(OfflineToolsOptimizeRejects, UnreadableFile) {
  const ToolRun run = optimize("VERTEX_SE2 0 0 0\n");
  EXPECT_NE(run.err.find("in.g2o:1:"), std::string::npos) << run.err;
}

// ---------------------------------------------------------------------------------------------
// Real data (../shared/data), skipped when absent.

TEST(OfflineToolsSharedData, RegistersVelodynePairLikeSmallGicp) {
  SEMMAP_REQUIRE_SHARED_DATA(data);
  const std::string dir = make_temp_dir("register_velodyne");
  const std::string pair = data + "/scans/velodyne_pair";
  std::ifstream in(pair + "/T_target_source.small_gicp.txt");
  Eigen::Matrix4d m;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) in >> m(r, c);
  ASSERT_TRUE(in) << "cannot read the reference transform";
  const Eigen::Isometry3d reference(m);
  const ToolRun run = run_semmap({"register", pair + "/source.pcd", pair + "/target.pcd", "--json"}, dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json j = nlohmann::json::parse(run.out);
  const Eigen::Isometry3d T = matrix_of(j.at("T_target_source"));
  EXPECT_LT((T.translation() - reference.translation()).norm(), 0.05) << T.matrix();
  EXPECT_LT(rotation_deg(T.linear(), reference.linear()), 0.5) << T.matrix();
  EXPECT_TRUE(j.at("converged").get<bool>());
  fs::remove_all(dir);
}

TEST(OfflineToolsSharedData, OptimisesIntelToTheSeSyncOptimum) {
  SEMMAP_REQUIRE_SHARED_DATA(data);
  const std::string dir = make_temp_dir("optimize_intel");
  const ToolRun run =
      run_semmap({"optimize", data + "/pose_graphs/intel.g2o", "--out", dir + "/intel.g2o", "--json"}, dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json j = nlohmann::json::parse(run.out);
  EXPECT_EQ(j.at("vertices").get<int>(), 1728);
  EXPECT_EQ(j.at("edges").get<int>(), 2512);
  EXPECT_EQ(j.at("kind").get<std::string>(), "se2");
  // SE-Sync's published certified optimum for intel: f* = 5.235e1.
  EXPECT_NEAR(j.at("final_se_sync").get<double>(), 52.35, 52.35 * 1e-3);
  EXPECT_EQ(read_g2o(dir + "/intel.g2o").vertices.size(), 1728u);
  fs::remove_all(dir);
}

// semmap map over the synthetic room: every output is written, one pose per scan, and the
// trajectory follows the known motion (a 2 cm bound: the room's walls are exact ray casts).
TEST(OfflineToolsMap, MapsTheSyntheticRoomAndWritesEveryOutput) {
  const std::string dir = make_temp_dir("map_room");
  ASSERT_EQ(run_semmap({"synth-scans", "--out", dir + "/scans", "--count", "20"}, dir).exit_code, 0);
  const ToolRun run = run_semmap({"map", "--scans", dir + "/scans", "--out", dir + "/map"}, dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.err.find("100% (20 of 20 scans)"), std::string::npos) << run.err;
  for (const char* name : {"trajectory.tum", "keyframes.tum", "odometry.tum", "graph.g2o", "map.pcd", "map.png"}) {
    EXPECT_TRUE(fs::exists(dir + "/map/" + name)) << name;
  }
  const Trajectory estimate = read_tum(dir + "/map/trajectory.tum");
  const Trajectory truth = read_tum(dir + "/scans/ground_truth.tum");
  ASSERT_EQ(estimate.size(), 20u);
  ASSERT_EQ(truth.size(), 20u);
  // Map frame = first scan: compare T_first_i of both.
  for (std::size_t i = 0; i < 20; ++i) {
    const Eigen::Isometry3d want = truth[0].T_frame_body.inverse() * truth[i].T_frame_body;
    EXPECT_LT((estimate[i].T_frame_body.translation() - want.translation()).norm(), 0.02) << "scan " << i;
  }
  EXPECT_EQ(read_g2o(dir + "/map/graph.g2o").vertices.size(), read_tum(dir + "/map/keyframes.tum").size());
  EXPECT_GT(read_pcd(dir + "/map/map.pcd").size(), 100u);
  fs::remove_all(dir);
}

// A CARMEN log as orebro's: every stamp 0, and a laser error code (32.767 m) below the range cut
// for the beams that see no wall. Mapped anyway, with one warning for each, and the weakest scan
// matches named. Scans of an L-shaped room (a rectangle would slide along its long walls), the
// laser at x = 1 .. 5.5 m, 0.5 m a scan, turning 5 deg a scan.
TEST(OfflineToolsMap, ACarmenLogWithZeroStampsAndAnErrorCodeMapsWithOneWarningEach) {
  const std::string dir = make_temp_dir("map_carmen_quirks");
  // Walls as segments (m): an 8 x 6 room with a 3 x 2 block cut out of one corner.
  const std::vector<std::array<double, 4>> walls = {{0, 0, 8, 0}, {8, 0, 8, 4}, {8, 4, 5, 4}, {5, 4, 5, 6},
                                                    {5, 6, 0, 6}, {0, 6, 0, 0}};
  CarmenLog log;
  for (int k = 0; k < 10; ++k) {
    LaserScan2D scan;
    scan.laser_pose = Eigen::Vector3d(1.0 + 0.5 * k, 2.0, 0.087 * k);
    scan.odom_pose = scan.laser_pose;
    scan.angle_min_rad = -M_PI / 2;
    scan.angle_increment_rad = carmen_flaser_angle_increment_rad(181);
    for (int b = 0; b < 181; ++b) {
      const double a = scan.laser_pose.z() + scan.angle_min_rad + b * scan.angle_increment_rad;
      const Eigen::Vector2d o = scan.laser_pose.head<2>(), d(std::cos(a), std::sin(a));
      double best = 32.767;  // the error code: no wall within reach
      for (const auto& w : walls) {
        const Eigen::Vector2d p(w[0], w[1]), e(w[2] - w[0], w[3] - w[1]);
        const double den = d.x() * e.y() - d.y() * e.x();
        if (std::abs(den) < 1e-12) continue;
        const Eigen::Vector2d q = p - o;
        const double t = (q.x() * e.y() - q.y() * e.x()) / den, u = (q.x() * d.y() - q.y() * d.x()) / den;
        if (t > 0 && u >= 0 && u <= 1 && t < best) best = t;
      }
      scan.ranges_m.push_back(static_cast<float>(b % 9 == 0 ? 32.767 : best));  // every 9th beam: error code
    }
    log.front_scans.push_back(scan);
  }
  write_carmen(dir + "/quirks.log", log);
  const ToolRun run = run_semmap({"map", "--carmen", dir + "/quirks.log", "--out", dir + "/map"}, dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.err.find("semmap map: warning: " + dir + "/quirks.log: all 10 scans carry the same stamp (0)"),
            std::string::npos) << run.err;
  EXPECT_NE(run.err.find("readings of 32.767 m and above (the log's largest, repeated: a laser error code) are taken as "
                         "no return"),
            std::string::npos) << run.err;
  EXPECT_NE(run.out.find("scan matching: "), std::string::npos) << run.out;
  const Trajectory estimate = read_tum(dir + "/map/trajectory.tum");
  ASSERT_EQ(estimate.size(), 10u);
  for (std::size_t k = 0; k < 10; ++k) {  // the map frame is the first scan's
    const Eigen::Vector2d want(0.5 * static_cast<double>(k), 0.0);
    EXPECT_LT((estimate[k].T_frame_body.translation().head<2>() - want).norm(), 0.05) << "scan " << k;
  }
  fs::remove_all(dir);
}

TEST(OfflineToolsMap, BadInputIsNamedAndExitsTwo) {
  const std::string dir = make_temp_dir("map_bad");
  fs::create_directories(dir + "/empty");
  ToolRun run = run_semmap({"map", "--scans", dir + "/empty", "--out", dir + "/out"}, dir);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find(dir + "/empty: no .pcd or .ply scans in the directory"), std::string::npos) << run.err;

  ASSERT_EQ(run_semmap({"synth-scans", "--out", dir + "/scans", "--count", "3"}, dir).exit_code, 0);
  write_file(dir + "/two.tum", "1.0 0 0 0 0 0 0 1\n2.0 0 0 0 0 0 0 1\n");
  run = run_semmap({"map", "--scans", dir + "/scans", "--odometry", dir + "/two.tum", "--out", dir + "/out"}, dir);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find(dir + "/two.tum: 2 poses for 3 scans"), std::string::npos) << run.err;

  write_file(dir + "/scans/000001.pcd", "# not a PCD\nVERSION 0.7\n");
  run = run_semmap({"map", "--scans", dir + "/scans", "--out", dir + "/out"}, dir);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find(dir + "/scans/000001.pcd"), std::string::npos) << run.err;

  run = run_semmap({"map", "--out", dir + "/out"}, dir);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("give exactly one of --scans DIR, --carmen LOG or --kitti DIR"), std::string::npos) << run.err;
  run = run_semmap({"map", "--carmen", dir + "/missing.log", "--out", dir + "/out"}, dir);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find(dir + "/missing.log"), std::string::npos) << run.err;
  EXPECT_FALSE(fs::exists(dir + "/out")) << "nothing is written for rejected input";
  fs::remove_all(dir);
}

// Outputs never destroy inputs (issue 18): an --out that is, contains or lies inside an input is
// refused (rc 2, both named) before any work, and the input is left as it was.
TEST(OfflineToolsOutputs, AnOutputThatIsContainsOrLiesInsideAnInputIsRefused) {
  const std::string dir = make_temp_dir("out_in");
  ASSERT_EQ(run_semmap({"synth-scans", "--out", dir + "/scans", "--count", "3"}, dir).exit_code, 0);
  fs::copy_file(dir + "/scans/000000.pcd", dir + "/X.pcd");
  const std::string cloud = read_file(dir + "/X.pcd");
  ToolRun run = run_semmap({"shelves", dir + "/X.pcd", "--site", std::string(SEMMAP_SOURCE_DIR) + "/config/sites/coop.yaml",
                            "--out", dir + "/X.pcd"}, dir);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(run.err, "semmap: --out " + dir + "/X.pcd is the input cloud " + dir +
                         "/X.pcd: refusing to overwrite an input (choose another --out)\n");
  EXPECT_EQ(read_file(dir + "/X.pcd"), cloud);

  write_file(dir + "/t.csv", "0,1,0,0,0,0\n");
  run = run_semmap({"flow", dir + "/t.csv", "--out", dir + "/./t.csv"}, dir);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("is the input tracks " + dir + "/t.csv"), std::string::npos) << run.err;
  EXPECT_EQ(read_file(dir + "/t.csv"), "0,1,0,0,0,0\n");

  write_file(dir + "/in.g2o", "VERTEX_SE2 0 0 0 0\n");
  run = run_semmap({"optimize", dir + "/in.g2o", "--out", dir + "/in.g2o"}, dir);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("is the input in " + dir + "/in.g2o"), std::string::npos) << run.err;

  // map --scans S --out S would map its own map.pcd as a scan the next time.
  run = run_semmap({"map", "--scans", dir + "/scans", "--out", dir + "/scans"}, dir);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("--out " + dir + "/scans is the input --scans " + dir + "/scans"), std::string::npos) << run.err;
  run = run_semmap({"map", "--scans", dir + "/scans", "--out", dir + "/scans/map"}, dir);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("lies inside the input --scans"), std::string::npos) << run.err;
  run = run_semmap({"map", "--scans", dir + "/scans", "--out", dir}, dir);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("--out " + dir + " contains the input --scans " + dir + "/scans"), std::string::npos) << run.err;
  EXPECT_EQ(std::distance(fs::directory_iterator(dir + "/scans"), fs::directory_iterator()), 4);  // 3 scans + truth
  fs::remove_all(dir);
}

// An --out that cannot be created is refused before the work (map and occupancy used to compute
// everything first); a good run leaves no staging folder behind.
TEST(OfflineToolsOutputs, AnUnwritableOutIsRefusedBeforeTheWork) {
  const std::string dir = make_temp_dir("out_unwritable");
  ASSERT_EQ(run_semmap({"synth-scans", "--out", dir + "/scans", "--count", "3"}, dir).exit_code, 0);
  write_file(dir + "/file", "a file where a folder would go\n");
  ToolRun run = run_semmap({"map", "--scans", dir + "/scans", "--out", dir + "/file/map"}, dir);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(run.err, "semmap: --out " + dir + "/file/map: cannot be created: " + dir + "/file exists and is not a folder\n");
  run = run_semmap({"occupancy", "--map-dir", dir + "/nowhere", "--out", dir + "/file"}, dir);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(run.err, "semmap: --out " + dir + "/file: the output folder exists and is not a folder\n");
  run = run_semmap({"shelves", dir + "/scans/000000.pcd", "--site", dir + "/nowhere.yaml", "--out", dir + "/file/s.json"}, dir);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("--out " + dir + "/file: the output folder exists and is not a folder"), std::string::npos) << run.err;

  run = run_semmap({"map", "--scans", dir + "/scans", "--out", dir + "/map"}, dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  for (const auto& entry : fs::directory_iterator(dir + "/map")) {
    EXPECT_EQ(entry.path().filename().string().rfind(".semmap-partial", 0), std::string::npos) << entry.path();
  }
  EXPECT_TRUE(fs::exists(dir + "/map/map.pcd"));
  fs::remove_all(dir);
}

// `semmap ... | head -1`: a closed stdout must not kill the run (SIGPIPE): it finishes and writes.
TEST(OfflineToolsOutputs, AClosedStdoutDoesNotStopTheRun) {
  const std::string dir = make_temp_dir("sigpipe_cli");
  int fds[2];
  ASSERT_EQ(::pipe(fds), 0);
  ::close(fds[0]);  // the reader is gone before the first write
  const std::string semmap = std::string(SEMMAP_BINARY_DIR) + "/bin/semmap";
  const std::string out = dir + "/scans";
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::signal(SIGPIPE, SIG_DFL);  // as a shell starts it
    ::dup2(fds[1], STDOUT_FILENO);
    const int null = ::open("/dev/null", O_WRONLY);
    ::dup2(null, STDERR_FILENO);
    ::execl(semmap.c_str(), semmap.c_str(), "synth-scans", "--out", out.c_str(), "--count", "2", static_cast<char*>(nullptr));
    ::_exit(127);
  }
  ::close(fds[1]);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  EXPECT_TRUE(WIFEXITED(status)) << "killed by signal " << (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
  if (WIFEXITED(status)) {
    EXPECT_EQ(WEXITSTATUS(status), 0);
  }
  EXPECT_TRUE(fs::exists(out + "/ground_truth.tum"));
  fs::remove_all(dir);
}

// semmap --limits FILE.yaml: strict (an unknown key or a zero is named), and applied.
TEST(OfflineToolsOutputs, LimitsFileIsStrictAndApplies) {
  const std::string dir = make_temp_dir("cli_limits");
  write_file(dir + "/typo.yaml", "max_file_byte: 10\n");
  ToolRun run = run_semmap({"--limits", dir + "/typo.yaml", "info", dir + "/typo.yaml"}, dir);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find(dir + "/typo.yaml:1: max_file_byte: unknown key"), std::string::npos) << run.err;
  write_file(dir + "/zero.yaml", "max_elements: 0\n");
  run = run_semmap({"--limits", dir + "/zero.yaml", "info", dir + "/zero.yaml"}, dir);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find(dir + "/zero.yaml:1: max_elements: must be > 0 (got 0)"), std::string::npos) << run.err;
  // A map YAML larger than max_file_bytes is refused naming it (declutter reads it bounded).
  write_file(dir + "/small.yaml", "max_file_bytes: 8\n");
  write_file(dir + "/grid.yaml", "image: grid.pgm\nresolution: 0.1\norigin: [0, 0, 0]\noccupied_thresh: 0.65\nfree_thresh: 0.2\nnegate: 0\n");
  run = run_semmap({"--limits", dir + "/small.yaml", "declutter", dir + "/grid.yaml", "--out", dir + "/out",
                    "--occupied-thresh", "0.5"}, dir);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find(dir + "/grid.yaml: the file has"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("max_file_bytes = 8 bytes"), std::string::npos) << run.err;
  // The limits hold for the libraries' readers too, not only the tools' own reads.
  write_file(dir + "/cloud.pcd", "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 1\nHEIGHT 1\n"
                                 "POINTS 1\nDATA ascii\n1 2 3\n");
  run = run_semmap({"--limits", dir + "/small.yaml", "info", dir + "/cloud.pcd"}, dir);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find(dir + "/cloud.pcd: the file has"), std::string::npos) << run.err;
  fs::remove_all(dir);
}


// semmap generate-world as a user runs it: a world file that semmap simulate takes, the same bytes
// for the same seed, and a bad kind refused.
TEST(OfflineToolsGenerateWorld, WritesAWorldTheSimulatorRuns) {
  const std::string dir = make_temp_dir("generate_world");
  const ToolRun run = run_semmap({"generate-world", "--seed", "2", "--kind", "two-halls", "--out", dir + "/w.yaml",
                                  "--png", dir + "/w.png"}, dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("generated_two-halls_2: 2 halls"), std::string::npos) << run.out;
  const ToolRun again = run_semmap({"generate-world", "--seed", "2", "--kind", "two-halls", "--out", dir + "/w2.yaml"}, dir);
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(read_file(dir + "/w.yaml"), read_file(dir + "/w2.yaml"));
  EXPECT_EQ(read_file(dir + "/w.png").substr(1, 3), "PNG");
  const ToolRun sim = run_semmap({"simulate", "--world", dir + "/w.yaml", "--out", dir + "/sim", "--ground-truth-only"}, dir);
  ASSERT_EQ(sim.exit_code, 0) << sim.err;
  EXPECT_TRUE(std::filesystem::exists(dir + "/sim/ground_truth/pick_slots.json")) << sim.out;
  const ToolRun bad = run_semmap({"generate-world", "--kind", "wide", "--out", dir + "/x.yaml"}, dir);
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--kind"), std::string::npos) << bad.err;
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace semmap::testing
