#include <gtest/gtest.h>

#include "semmap/pose_graph/keyframe_graph.hpp"

namespace semmap::pose_graph {
namespace {

Keyframe keyframe_at(std::uint64_t id, double x_m) {
  Keyframe k;
  k.id = id;
  k.stamp_ns = static_cast<std::int64_t>(id) * 1'000'000'000;
  k.T_odom_sensor.translation() = Eigen::Vector3d(x_m, 0, 0);
  k.covariance_from_previous = Covariance6::Identity() * 1e-4;
  for (int i = 0; i < 50; ++i) k.cloud.points.emplace_back(static_cast<float>(i) * 0.1f, 1.f, 0.f);
  return k;
}

TEST(KeyframeGraph, ChainsKeyframesBridgesAGapAndRejectsIdsThatDoNotIncrease) {
  KeyframeGraphOptions options;
  options.loop_closure.enabled = false;
  KeyframeGraph graph(options);
  graph.add(keyframe_at(0, 0.0));
  graph.add(keyframe_at(1, 1.0));
  graph.add(keyframe_at(3, 3.2));  // keyframe 2 never arrived
  ASSERT_EQ(graph.nodes().size(), 3u);
  ASSERT_EQ(graph.edges().size(), 2u);
  EXPECT_EQ(graph.edges()[1].from, 1u);
  EXPECT_EQ(graph.edges()[1].to, 2u);
  EXPECT_NEAR(graph.edges()[1].T_from_to.translation().x(), 2.2, 1e-12);
  EXPECT_NEAR(graph.nodes()[2].T_map_sensor.translation().x(), 3.2, 1e-12);
  EXPECT_THROW(graph.add(keyframe_at(3, 4.0)), std::invalid_argument);
  const PoseGraph g2o = graph.to_pose_graph();
  EXPECT_EQ(g2o.vertices.size(), 3u);
  EXPECT_TRUE(g2o.vertices[0].fixed);
  EXPECT_EQ(g2o.edges[0].information.rows(), 6);
  // Odometry frame = map frame until a loop closure moves something.
  EXPECT_TRUE(graph.T_map_odom().isApprox(Eigen::Isometry3d::Identity()));
  EXPECT_EQ(graph.map_cloud(0.0).size(), 150u);
}

TEST(KeyframeGraph, InformationOfAQuaternionEdgeIsFourTimesTheRotationVectors) {
  Covariance6 c = Covariance6::Identity() * 0.01;
  const Eigen::MatrixXd se3 = information_from_covariance(PoseGraph::Kind::kSE3, c);
  EXPECT_NEAR(se3(0, 0), 100.0, 1e-9);
  EXPECT_NEAR(se3(3, 3), 400.0, 1e-9);  // q_v = theta / 2
  const Eigen::MatrixXd se2 = information_from_covariance(PoseGraph::Kind::kSE2, c);
  ASSERT_EQ(se2.rows(), 3);
  EXPECT_NEAR(se2(2, 2), 100.0, 1e-9);  // yaw, no quaternion factor in 2D
}

}  // namespace
}  // namespace semmap::pose_graph
