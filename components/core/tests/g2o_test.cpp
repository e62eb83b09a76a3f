#include "semmap/core/g2o.hpp"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include <gtest/gtest.h>

#include "corpus.hpp"
#include "semmap/core/io_error.hpp"

namespace semmap {
namespace {

using Kind = PoseGraph::Kind;

std::string error_of(const std::string& text) {
  try {
    parse_g2o(text, "g.g2o");
  } catch (const ParseError& e) {
    return e.what();
  }
  return "no error";
}

std::string temp_path(const std::string& name) { return (std::filesystem::temp_directory_path() / name).string(); }

// A symmetric positive definite information matrix with off-diagonal terms, so that the layout
// of the upper triangle is exercised.
Eigen::MatrixXd random_information(int n, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::MatrixXd a(n, n);
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c) a(r, c) = u(rng);
  return a * a.transpose() + Eigen::MatrixXd::Identity(n, n) * 0.1;
}

void expect_same_graph(const PoseGraph& back, const PoseGraph& graph) {
  EXPECT_EQ(back.kind, graph.kind);
  ASSERT_EQ(back.vertices.size(), graph.vertices.size());
  for (std::size_t k = 0; k < graph.vertices.size(); ++k) {
    const PoseGraph::Vertex& a = back.vertices[k];
    const PoseGraph::Vertex& b = graph.vertices[k];
    EXPECT_EQ(a.id, b.id);
    EXPECT_EQ(a.has_estimate, b.has_estimate) << "vertex " << b.id;
    EXPECT_EQ(a.fixed, b.fixed) << "vertex " << b.id;
    EXPECT_TRUE(a.T_world_vertex.isApprox(b.T_world_vertex, 1e-9)) << "vertex " << b.id;
  }
  ASSERT_EQ(back.edges.size(), graph.edges.size());
  for (std::size_t k = 0; k < graph.edges.size(); ++k) {
    const PoseGraph::Edge& a = back.edges[k];
    const PoseGraph::Edge& b = graph.edges[k];
    EXPECT_EQ(a.from, b.from);
    EXPECT_EQ(a.to, b.to);
    EXPECT_LT((a.T_from_to.matrix() - b.T_from_to.matrix()).cwiseAbs().maxCoeff(), 1e-9) << "edge " << k;
    ASSERT_EQ(a.information.rows(), b.information.rows());
    ASSERT_EQ(a.information.cols(), b.information.cols());
    EXPECT_LT((a.information - b.information).cwiseAbs().maxCoeff(), 1e-9) << "edge " << k;
  }
}

PoseGraph::Vertex vertex(int id, const Eigen::Isometry3d& T, bool fixed = false, bool has_estimate = true) {
  PoseGraph::Vertex v;
  v.id = id;
  v.T_world_vertex = T;
  v.fixed = fixed;
  v.has_estimate = has_estimate;
  return v;
}

Eigen::Isometry3d planar(double x, double y, double theta) {
  return Eigen::Translation3d(x, y, 0.0) * Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitZ());
}

TEST(G2o, RoundTrip2D) {
  std::mt19937 rng(7);
  PoseGraph graph;
  graph.kind = Kind::kSE2;
  // Ids need not be contiguous; vertex 9 has no VERTEX line, only edges name it.
  graph.vertices = {vertex(0, planar(0, 0, 0), true), vertex(1, planar(1.25, -0.5, 0.3)),
                    vertex(4, planar(-3.0, 2.0, -3.1)), vertex(9, Eigen::Isometry3d::Identity(), false, false)};
  const std::vector<std::pair<int, int>> pairs = {{0, 1}, {1, 4}, {4, 9}, {9, 0}, {0, 1}};
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    PoseGraph::Edge e;
    e.from = pairs[k].first;
    e.to = pairs[k].second;
    e.T_from_to = planar(0.1 * static_cast<double>(k), 1.0 / 3.0, 0.7 - 0.4 * static_cast<double>(k));
    e.information = random_information(3, rng);
    graph.edges.push_back(e);
  }
  const std::string path = temp_path("semmap_g2o_test_2d.g2o");
  write_g2o(path, graph);
  const PoseGraph back = read_g2o(path);
  expect_same_graph(back, graph);
  ASSERT_NE(back.find(9), nullptr);
  EXPECT_FALSE(back.find(9)->has_estimate);
  EXPECT_EQ(back.find(5), nullptr);
  std::filesystem::remove(path);
}

TEST(G2o, RoundTrip3D) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  PoseGraph graph;
  graph.kind = Kind::kSE3;
  for (int id = 0; id < 6; ++id) {
    const Eigen::Quaterniond q = Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized();
    graph.vertices.push_back(vertex(id * 2, Eigen::Translation3d(u(rng), u(rng), u(rng)) * q, id == 0 || id == 3));
  }
  for (int k = 0; k < 8; ++k) {
    PoseGraph::Edge e;
    e.from = 2 * (k % 6);
    e.to = 2 * ((k + 1 + k / 6) % 6);
    const Eigen::Quaterniond q = Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized();
    e.T_from_to = Eigen::Translation3d(u(rng), u(rng), u(rng)) * q;
    e.information = random_information(6, rng) * 1e4;
    graph.edges.push_back(e);
  }
  const std::string path = temp_path("semmap_g2o_test_3d.g2o");
  write_g2o(path, graph);
  const PoseGraph back = read_g2o(path);
  expect_same_graph(back, graph);
  // Not byte-identical when written again (quaternion -> matrix -> quaternion moves the last
  // digit), but a second generation still reproduces the graph.
  const std::string path2 = temp_path("semmap_g2o_test_3d_again.g2o");
  write_g2o(path2, back);
  expect_same_graph(read_g2o(path2), graph);
  std::filesystem::remove(path2);
}

TEST(G2o, ReadsValuesIntoTheirPlaces) {
  const PoseGraph g2 = parse_g2o(
      "# comment\n\n  VERTEX_SE2 3 1 2 0.5\r\nVERTEX_SE2 1 0 0 0\nFIX 3\n"
      "EDGE_SE2 3 1 1 2 0.5 4 1 2 5 3 6\n",
      "a.g2o");
  EXPECT_EQ(g2.kind, Kind::kSE2);
  ASSERT_EQ(g2.vertices.size(), 2u);
  EXPECT_EQ(g2.vertices[0].id, 1);  // sorted by id, not file order
  EXPECT_TRUE(g2.vertices[1].fixed);
  EXPECT_FALSE(g2.vertices[0].fixed);
  EXPECT_TRUE(g2.vertices[1].T_world_vertex.isApprox(planar(1, 2, 0.5), 1e-12));
  ASSERT_EQ(g2.edges.size(), 1u);
  EXPECT_EQ(g2.edges[0].from, 3);
  EXPECT_EQ(g2.edges[0].to, 1);
  EXPECT_TRUE(g2.edges[0].T_from_to.isApprox(planar(1, 2, 0.5), 1e-12));
  Eigen::Matrix3d expected;  // the upper triangle, row-major, mirrored
  expected << 4, 1, 2, 1, 5, 3, 2, 3, 6;
  EXPECT_EQ(Eigen::Matrix3d(g2.edges[0].information), expected);

  // A quaternion a little off unit length is accepted and normalised.
  const PoseGraph g3 = parse_g2o(
      "VERTEX_SE3:QUAT 0 1 2 3 0 0 0.7071 0.7076\n"
      "EDGE_SE3:QUAT 0 5 1 2 3 0 0 0 1  1 0.1 0 0 0 0  2 0 0 0 0  3 0 0 0  4 0 0  5 0.2  6\n",
      "c.g2o");
  EXPECT_EQ(g3.kind, Kind::kSE3);
  const Eigen::Quaterniond q(g3.vertices[0].T_world_vertex.linear());
  EXPECT_NEAR(q.norm(), 1.0, 1e-12);
  EXPECT_NEAR(std::abs(q.z()), 0.7071 / std::hypot(0.7071, 0.7076), 1e-9);
  EXPECT_EQ(g3.vertices[0].T_world_vertex.translation(), Eigen::Vector3d(1, 2, 3));
  const Eigen::MatrixXd& i6 = g3.edges[0].information;
  ASSERT_EQ(i6.rows(), 6);
  EXPECT_EQ(i6(0, 1), 0.1);
  EXPECT_EQ(i6(1, 0), 0.1);
  EXPECT_EQ(i6(4, 5), 0.2);
  EXPECT_EQ(i6(5, 4), 0.2);
  EXPECT_EQ(i6.diagonal(), (Eigen::Matrix<double, 6, 1>() << 1, 2, 3, 4, 5, 6).finished());
  ASSERT_NE(g3.find(5), nullptr);
  EXPECT_FALSE(g3.find(5)->has_estimate);
  EXPECT_TRUE(g3.find(5)->T_world_vertex.isApprox(Eigen::Isometry3d::Identity()));

  // Positive semi-definite but singular (rank 1), as an unobservable direction would give.
  EXPECT_NO_THROW(parse_g2o("EDGE_SE2 0 1 0 0 0 1 1 0 1 0 0\n", "d.g2o"));
  // FIX may come before the vertex it fixes, and may name several ids.
  const PoseGraph fixed = parse_g2o("FIX 0 1\nEDGE_SE2 0 1 0 0 0 1 0 0 1 0 1\n", "e.g2o");
  EXPECT_TRUE(fixed.vertices[0].fixed && fixed.vertices[1].fixed);
}

// SE-Sync's cubicle: 6x6 information matrices that are indefinite as a whole although their
// translation block (x y z) and rotation block (qx qy qz) are each positive semi-definite. Here
// I11 = I44 = 10 with the cross term I14 = 20: the (x, qx) pair has eigenvalues 30 and -10.
TEST(G2o, IndefiniteInformationWithPsdBlocksIsReadAsSeSyncDoesWithOneWarning) {
  const std::string psd_row1 = " 10 0 0 1 0 0";    // I11 .. I16: a small cross term, PSD as a whole
  const std::string bad_row1 = " 10 0 0 20 0 0";   // I14 = 20: indefinite
  const std::string rest = " 10 0 0 0 0  10 0 0 0  10 0 0  10 0  10\n";  // I22 .. I66: diagonal 10
  const std::string edge = "EDGE_SE3:QUAT ";
  const std::string text = "# cubicle-like\nVERTEX_SE3:QUAT 0 0 0 0 0 0 0 1\nVERTEX_SE3:QUAT 1 1 0 0 0 0 0 1\n" + edge +
                           "0 1 1 0 0 0 0 0 1" + psd_row1 + rest + edge + "1 2 1 0 0 0 0 0 1" + bad_row1 + rest +
                           edge + "2 3 1 0 0 0 0 0 1" + bad_row1 + rest;
  const PoseGraph g = parse_g2o(text, "cubicle.g2o");
  ASSERT_EQ(g.edges.size(), 3u);
  EXPECT_EQ(g.edges_with_cross_information_dropped, 2u);
  ASSERT_EQ(g.warnings.size(), 1u);  // one for the file, not one per edge
  EXPECT_EQ(g.warnings[0],
            "cubicle.g2o:5: 2 of 3 edges (the first on this line) have an information matrix that is not positive "
            "semi-definite while its translation and rotation blocks are; read as SE-Sync reads them: those blocks "
            "kept, the translation-rotation cross terms (I14 .. I36) dropped (set to 0)");
  // A PSD matrix is kept exactly as written, cross term included.
  EXPECT_EQ(g.edges[0].information(0, 3), 1.0);
  EXPECT_EQ(g.edges[0].information(3, 0), 1.0);
  const Eigen::Matrix<double, 6, 6> expected = 10 * Eigen::Matrix<double, 6, 6>::Identity();
  for (const std::size_t k : {1u, 2u}) EXPECT_EQ(Eigen::MatrixXd(g.edges[k].information), Eigen::MatrixXd(expected)) << k;

  // EDGE_SE2: the translation block (I11 I12 I22) and I33 kept, I13 and I23 dropped.
  const PoseGraph g2 = parse_g2o("VERTEX_SE2 0 0 0 0\nEDGE_SE2 0 1 1 0 0 1 0.5 2 4 1 1\n", "c2.g2o");
  ASSERT_EQ(g2.warnings.size(), 1u);
  EXPECT_EQ(g2.warnings[0],
            "c2.g2o:2: 1 of 1 edges (the first on this line) have an information matrix that is not positive "
            "semi-definite while its translation and rotation blocks are; read as SE-Sync reads them: those blocks "
            "kept, the translation-rotation cross terms (I13 I23) dropped (set to 0)");
  Eigen::Matrix3d expected2;
  expected2 << 1, 0.5, 0, 0.5, 4, 0, 0, 0, 1;
  EXPECT_EQ(Eigen::Matrix3d(g2.edges[0].information), expected2);

  // Files with PSD matrices get no warning.
  EXPECT_TRUE(parse_g2o("EDGE_SE2 0 1 0 0 0 1 0 0 1 0 1\n", "d.g2o").warnings.empty());

  // A translation or rotation block that is itself not PSD stays an error, naming file and line.
  EXPECT_EQ(error_of("VERTEX_SE3:QUAT 0 0 0 0 0 0 0 1\n" + edge + "0 1 1 0 0 0 0 0 1" + bad_row1 +
                     " 10 0 0 0 0  10 0 0 0  10 0 0  10 30  10\n"),
            "g.g2o:2: information matrix is not positive semi-definite (smallest eigenvalue -20), nor is its "
            "rotation block (I44 .. I66) (smallest eigenvalue -20)");
  const std::string se2_error = error_of("EDGE_SE2 0 1 1 0 0 1 3 2 1 1 1\n");
  EXPECT_EQ(se2_error.rfind("g.g2o:1: information matrix is not positive semi-definite", 0), 0u) << se2_error;
  EXPECT_NE(se2_error.find(", nor is its translation block (I11 I12 I22) (smallest eigenvalue -2)"), std::string::npos)
      << se2_error;
}

TEST(G2o, EdgesOnlyFileGivesVerticesWithoutEstimate) {
  const PoseGraph g = parse_g2o(
      "EDGE_SE2 0 1 1 0 0 1 0 0 1 0 1\nEDGE_SE2 1 2 1 0 0 1 0 0 1 0 1\nEDGE_SE2 2 0 -2 0 0 1 0 0 1 0 1\n", "m.g2o");
  ASSERT_EQ(g.vertices.size(), 3u);
  for (const auto& v : g.vertices) {
    EXPECT_FALSE(v.has_estimate);
    EXPECT_TRUE(v.T_world_vertex.isApprox(Eigen::Isometry3d::Identity()));
  }
  // A VERTEX line after an edge named the vertex supplies its estimate.
  const PoseGraph late = parse_g2o("EDGE_SE2 0 1 1 0 0 1 0 0 1 0 1\nVERTEX_SE2 1 5 0 0\n", "l.g2o");
  EXPECT_FALSE(late.find(0)->has_estimate);
  EXPECT_TRUE(late.find(1)->has_estimate);
  EXPECT_EQ(late.find(1)->T_world_vertex.translation().x(), 5.0);
}

TEST(G2o, RejectsBadLinesWithFileAndLine) {
  const std::string v2 = "VERTEX_SE2 0 0 0 0\n";
  const std::string v3 = "VERTEX_SE3:QUAT 0 0 0 0 0 0 0 1\n";
  const std::string e3_info = " 1 0 0 0 0 0 1 0 0 0 0 1 0 0 0 1 0 0 1 0 1\n";
  // Field counts.
  EXPECT_EQ(error_of("VERTEX_SE2 0 0 0\n"), "g.g2o:1: VERTEX_SE2 expects 4 values (id x y theta), got 3");
  EXPECT_EQ(error_of(v2 + "EDGE_SE2 0 1 0 0 0 1 0 0 1 0 1 7\n"),
            "g.g2o:2: EDGE_SE2 expects 11 values (i j dx dy dtheta I11 I12 I13 I22 I23 I33), got 12");
  EXPECT_EQ(error_of("VERTEX_SE3:QUAT 0 0 0 0 0 0 1\n"),
            "g.g2o:1: VERTEX_SE3:QUAT expects 8 values (id x y z qx qy qz qw), got 7");
  EXPECT_EQ(error_of("EDGE_SE3:QUAT 0 1 0 0 0 0 0 0 1 1\n"),
            "g.g2o:1: EDGE_SE3:QUAT expects 30 values (i j ... I66), got 10");
  EXPECT_EQ(error_of("FIX\n"), "g.g2o:1: FIX expects at least 1 vertex id, got 0");
  // Numbers.
  EXPECT_EQ(error_of("# c\nVERTEX_SE2 0 1 x 0\n"), "g.g2o:2: y is not a finite number: 'x'");
  // With several bad values, the first one in the line is named.
  EXPECT_EQ(error_of("VERTEX_SE2 0 a b 0\n"), "g.g2o:1: x is not a finite number: 'a'");
  EXPECT_EQ(error_of("VERTEX_SE3:QUAT 0 0 0 0 a 0 0 b\n"), "g.g2o:1: qx is not a finite number: 'a'");
  EXPECT_EQ(error_of("VERTEX_SE2 0 nan 0 0\n"), "g.g2o:1: x is not a finite number: 'nan'");
  EXPECT_EQ(error_of("VERTEX_SE2 0 0 0 inf\n"), "g.g2o:1: theta is not a finite number: 'inf'");
  EXPECT_EQ(error_of("VERTEX_SE2 0 1e309 0 0\n"), "g.g2o:1: x is out of the range of a double: '1e309'");
  EXPECT_EQ(error_of("VERTEX_SE2 0 1,5 0 0\n"), "g.g2o:1: x is not a finite number: '1,5'");
  EXPECT_EQ(error_of(v3 + "EDGE_SE3:QUAT 0 1 0 0 0 0 0 0 1 1 0 0 0 0 0 1 0 0 0 0 1 0 0 0 1 0 0 1 0 z\n"),
            "g.g2o:2: I66 is not a finite number: 'z'");
  // Ids.
  EXPECT_EQ(error_of("VERTEX_SE2 -1 0 0 0\n"), "g.g2o:1: id is a negative vertex id: -1");
  EXPECT_EQ(error_of("VERTEX_SE2 1.5 0 0 0\n"), "g.g2o:1: id is not an integer vertex id: '1.5'");
  EXPECT_EQ(error_of("VERTEX_SE2 4294967296 0 0 0\n"), "g.g2o:1: id is not an integer vertex id: '4294967296'");
  EXPECT_EQ(error_of(v2 + "EDGE_SE2 0 -3 0 0 0 1 0 0 1 0 1\n"), "g.g2o:2: j is a negative vertex id: -3");
  EXPECT_EQ(error_of(v2 + "FIX -2\n"), "g.g2o:2: id is a negative vertex id: -2");
  EXPECT_EQ(error_of(v2 + "VERTEX_SE2 1 0 0 0\nVERTEX_SE2 0 1 1 1\n"),
            "g.g2o:3: duplicate vertex id 0 (first defined on line 1)");
  EXPECT_EQ(error_of(v2 + "EDGE_SE2 0 0 0 0 0 1 0 0 1 0 1\n"), "g.g2o:2: edge connects vertex 0 to itself");
  EXPECT_EQ(error_of(v2 + "\nFIX 0 7\n"), "g.g2o:3: FIX of vertex 7, which no vertex or edge names");
  // Quaternions.
  EXPECT_EQ(error_of("VERTEX_SE3:QUAT 0 0 0 0 0 0 0 1.002\n"),
            "g.g2o:1: quaternion is not of unit length (|q| = 1.002000)");
  EXPECT_EQ(error_of(v3 + "EDGE_SE3:QUAT 0 1 0 0 0 0 0 0 0" + e3_info),
            "g.g2o:2: quaternion is not of unit length (|q| = 0.000000)");
  // Information matrices.
  EXPECT_EQ(error_of(v2 + "EDGE_SE2 0 1 0 0 0 1 0 0 -1 0 1\n"),
            "g.g2o:2: information matrix has a negative diagonal entry: I22 = -1");
  EXPECT_EQ(error_of(v2 + "EDGE_SE2 0 1 0 0 0 1 2 0 1 0 1\n"),
            "g.g2o:2: information matrix is not positive semi-definite (smallest eigenvalue -1), nor is its "
            "translation block (I11 I12 I22) (smallest eigenvalue -1)");
  EXPECT_EQ(error_of(v3 + "EDGE_SE3:QUAT 0 1 0 0 0 0 0 0 1 1 0 0 0 0 0 1 0 0 0 0 1 0 0 0 1 0 0 1 0 -4\n"),
            "g.g2o:2: information matrix has a negative diagonal entry: I66 = -4");
  EXPECT_EQ(error_of(v3 + "EDGE_SE3:QUAT 0 1 0 0 0 0 0 0 1 1 0 0 0 0 0 1 0 0 0 0 1 0 0 0 1 0 0 1 3 1\n"),
            "g.g2o:2: information matrix is not positive semi-definite (smallest eigenvalue -2), nor is its "
            "rotation block (I44 .. I66) (smallest eigenvalue -2)");
  // Elements and kinds.
  EXPECT_EQ(error_of(v2 + "VERTEX_XY 5 1 2\n"),
            "g.g2o:2: unsupported element 'VERTEX_XY' (only VERTEX_SE2, EDGE_SE2, VERTEX_SE3:QUAT, EDGE_SE3:QUAT "
            "and FIX are read)");
  EXPECT_EQ(error_of("PARAMS_SE3OFFSET 0 0 0 0 0 0 0 1\n"),
            "g.g2o:1: unsupported element 'PARAMS_SE3OFFSET' (only VERTEX_SE2, EDGE_SE2, VERTEX_SE3:QUAT, "
            "EDGE_SE3:QUAT and FIX are read)");
  EXPECT_EQ(error_of("# 2D\n" + v2 + "VERTEX_SE3:QUAT 1 0 0 0 0 0 0 1\n"),
            "g.g2o:3: VERTEX_SE3:QUAT in a 2D graph (line 2 is VERTEX_SE2): a file must be all-2D or all-3D");
  EXPECT_EQ(error_of(v3 + "EDGE_SE2 0 1 0 0 0 1 0 0 1 0 1\n"),
            "g.g2o:2: EDGE_SE2 in a 3D graph (line 1 is VERTEX_SE3:QUAT): a file must be all-2D or all-3D");
  EXPECT_EQ(error_of(""), "g.g2o: no VERTEX or EDGE element");
  EXPECT_EQ(error_of("# only a comment\n\n"), "g.g2o: no VERTEX or EDGE element");
  // A file that cannot be opened.
  try {
    read_g2o("/nonexistent/semmap.g2o");
    ADD_FAILURE() << "no error";
  } catch (const ParseError& e) {
    EXPECT_STREQ(e.what(), "/nonexistent/semmap.g2o: cannot open the file: No such file or directory");
  }
}

TEST(G2o, WriterRefusesGraphsTheFormatCannotHold) {
  const std::string path = temp_path("semmap_g2o_test_refused.g2o");
  PoseGraph g;
  EXPECT_THROW(write_g2o(path, g), std::invalid_argument);  // nothing to write; reading it would fail
  g.vertices = {vertex(0, planar(0, 0, 0)), vertex(1, planar(1, 0, 0))};
  PoseGraph::Edge e;
  e.from = 0;
  e.to = 1;
  e.information = Eigen::MatrixXd::Identity(3, 3);
  g.edges = {e};
  EXPECT_NO_THROW(write_g2o(path, g));
  PoseGraph bad = g;
  bad.vertices[1].T_world_vertex.translation().z() = 0.5;  // not planar
  EXPECT_THROW(write_g2o(path, bad), std::invalid_argument);
  bad = g;
  bad.edges[0].T_from_to = Eigen::Isometry3d(Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitX()));
  EXPECT_THROW(write_g2o(path, bad), std::invalid_argument);
  bad = g;
  bad.edges[0].information = Eigen::MatrixXd::Identity(6, 6);  // 3D information in a 2D graph
  EXPECT_THROW(write_g2o(path, bad), std::invalid_argument);
  bad = g;
  bad.edges[0].to = 7;  // not a vertex of the graph
  EXPECT_THROW(write_g2o(path, bad), std::invalid_argument);
  bad = g;
  bad.vertices.push_back(vertex(1, planar(0, 0, 0)));  // repeated id
  EXPECT_THROW(write_g2o(path, bad), std::invalid_argument);
  bad = g;
  bad.vertices.push_back(vertex(5, Eigen::Isometry3d::Identity(), false, false));  // no estimate, no edge
  EXPECT_THROW(write_g2o(path, bad), std::invalid_argument);
  EXPECT_THROW(write_g2o("/nonexistent/dir/x.g2o", g), std::runtime_error);
  std::filesystem::remove(path);
}

TEST(G2o, CorpusParsesOrRejects) {
  const std::string valid2d =
      "# small 2D graph\n"
      "VERTEX_SE2 0 0 0 0\n"
      "VERTEX_SE2 1 1.0 0.1 0.05\n"
      "VERTEX_SE2 2 2.0 0.2 1.5\n"
      "FIX 0\n"
      "EDGE_SE2 0 1 1.0 0.1 0.05 100 1.5 0 100 0 1000\n"
      "EDGE_SE2 1 2 1.0 0.1 1.45 115.187 -9.86523 -7.085 347.418 185.36 224.616\n"
      "EDGE_SE2 2 0 -2 -0.2 -1.5 44.6 -7.9 0 376.5 0 9745.8\n";
  const std::string valid3d =
      "VERTEX_SE3:QUAT 0 0 0 0 0 0 0 1\n"
      "VERTEX_SE3:QUAT 1 4.15448 -0.0665288 0.000389663 -0.0107791 0.00867285 -0.00190021 0.999902\n"
      "FIX 0\n"
      "EDGE_SE3:QUAT 0 1 4.15448 -0.0665288 0.000389663 -0.0107791 0.00867285 -0.00190021 0.999902 "
      "1 0 0 0 0 0 1 0 0 0 0 1 0 0 0 4.00073 -0.000375887 0.0691425 3.9997 -8.5017e-05 4.00118\n"
      "EDGE_SE3:QUAT 1 2 0.341895 -0.0416997 0.0330394 -0.00189341 0.00395691 0.0899835 0.995934 "
      "10 0 0 0 0 0 10 0 0 0 0 10 0 0 0 400.021 0.00193512 2.06612 399.993 0.496977 99.203\n";
  for (const std::string* valid : {&valid2d, &valid3d}) {
    ASSERT_NO_THROW(parse_g2o(*valid, "corpus.g2o"));
    const std::size_t rejected =
        testing::expect_parse_or_reject(*valid, [](const std::string& text) { parse_g2o(text, "corpus.g2o"); });
    EXPECT_GT(rejected, 0u);
    std::printf("[ corpus   ] %s: %zu mangled inputs rejected with a ParseError\n", valid == &valid2d ? "2D" : "3D",
                rejected);
  }
}

struct DataFile {
  const char* name;
  Kind kind;
  std::size_t vertices;
  std::size_t edges;
  bool has_estimates;
};

TEST(G2o, ReadsTheBenchmarkDatasets) {
  SEMMAP_REQUIRE_SHARED_DATA(data);
  // No dataset has a FIX line; every referenced id is 0..n-1. manhattan.g2o has no VERTEX line at
  // all: its 3500 vertices are the ids its 5453 edges name.
  const std::vector<DataFile> files = {
      {"intel.g2o", Kind::kSE2, 1728, 2512, true},          {"MIT.g2o", Kind::kSE2, 808, 827, true},
      {"manhattan.g2o", Kind::kSE2, 3500, 5453, false},     {"parking-garage.g2o", Kind::kSE3, 1661, 6275, true},
      {"sphere2500.g2o", Kind::kSE3, 2500, 4949, true},     {"tinyGrid3D.g2o", Kind::kSE3, 9, 11, true},
      {"smallGrid3D.g2o", Kind::kSE3, 125, 297, true}};
  for (const DataFile& f : files) {
    SCOPED_TRACE(f.name);
    const PoseGraph g = read_g2o(data + "/pose_graphs/" + f.name);
    EXPECT_EQ(g.kind, f.kind);
    EXPECT_EQ(g.vertices.size(), f.vertices);
    EXPECT_EQ(g.edges.size(), f.edges);
    // Every matrix is PSD as a whole: read exactly as written, no warning.
    EXPECT_TRUE(g.warnings.empty()) << g.warnings.front();
    EXPECT_EQ(g.edges_with_cross_information_dropped, 0u);
    std::size_t with_estimate = 0, fixed = 0;
    for (std::size_t k = 0; k < g.vertices.size(); ++k) {
      EXPECT_EQ(g.vertices[k].id, static_cast<int>(k));
      with_estimate += g.vertices[k].has_estimate ? 1 : 0;
      fixed += g.vertices[k].fixed ? 1 : 0;
    }
    EXPECT_EQ(with_estimate, f.has_estimates ? f.vertices : 0u);
    EXPECT_EQ(fixed, 0u);
  }
  // The first intel edge, to check the information layout on real text:
  // EDGE_SE2 0 1 0.144012 -0.004462 -0.017453 115.187 -9.86523 -7.085 347.418 185.36 224.616
  const PoseGraph intel = read_g2o(data + "/pose_graphs/intel.g2o");
  const PoseGraph::Edge& e = intel.edges.front();
  EXPECT_EQ(e.from, 0);
  EXPECT_EQ(e.to, 1);
  EXPECT_TRUE(e.T_from_to.isApprox(planar(0.144012, -0.004462, -0.017453), 1e-12));
  EXPECT_EQ(e.information(0, 2), -7.085);
  EXPECT_EQ(e.information(2, 1), 185.36);
  EXPECT_EQ(e.information(2, 2), 224.616);
}

TEST(G2o, LargestDatasetRoundTripsAndParsesFast) {
  SEMMAP_REQUIRE_SHARED_DATA(data);
  const std::string path = data + "/pose_graphs/parking-garage.g2o";
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  const auto start = std::chrono::steady_clock::now();
  const PoseGraph g = parse_g2o(text.str(), path);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  std::printf("[ timing   ] parse_g2o(parking-garage.g2o): %zu vertices, %zu edges in %.1f ms\n", g.vertices.size(),
              g.edges.size(), ms);
  const std::string out = temp_path("semmap_g2o_test_parking.g2o");
  write_g2o(out, g);
  expect_same_graph(read_g2o(out), g);
  std::filesystem::remove(out);
}

}  // namespace
}  // namespace semmap
