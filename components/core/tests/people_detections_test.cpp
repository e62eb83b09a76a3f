#include "semmap/core/people_detections.hpp"

#include <gtest/gtest.h>

#include "semmap/core/io_error.hpp"

namespace semmap {
namespace {

TEST(PeopleDetections, PlainTxyNeedsNoHeader) {
  const auto d = parse_people_detections_csv("0.1,1.5,-2\n\n0.1, 3,4\n0.2,1.6,-2\n", "plain.csv");
  ASSERT_EQ(d.size(), 3u);
  EXPECT_DOUBLE_EQ(d[0].stamp_s, 0.1);
  EXPECT_DOUBLE_EQ(d[0].x_m, 1.5);
  EXPECT_DOUBLE_EQ(d[0].y_m, -2.0);
  EXPECT_EQ(d[0].robot_id, "");
  EXPECT_DOUBLE_EQ(d[1].x_m, 3.0);
  EXPECT_DOUBLE_EQ(d[2].stamp_s, 0.2);
}

// The simulator's people/detections.csv: its truth columns are not read.
TEST(PeopleDetections, AHeaderNamesTheColumnsAndOthersAreIgnored) {
  const auto d = parse_people_detections_csv(
      "t,robot_id,x,y,true_positive,person_id\n0.500,robot1,10.0,2.5,1,7\n0.500,robot2,3,4,0,-1\n", "sim.csv");
  ASSERT_EQ(d.size(), 2u);
  EXPECT_EQ(d[0].robot_id, "robot1");
  EXPECT_DOUBLE_EQ(d[0].x_m, 10.0);
  EXPECT_DOUBLE_EQ(d[0].y_m, 2.5);
  EXPECT_EQ(d[1].robot_id, "robot2");
  const auto reordered = parse_people_detections_csv("y,x,t\n1,2,3\n", "yxt.csv");
  ASSERT_EQ(reordered.size(), 1u);
  EXPECT_DOUBLE_EQ(reordered[0].stamp_s, 3.0);
  EXPECT_DOUBLE_EQ(reordered[0].x_m, 2.0);
}

std::string error_of(const std::string& text) {
  try {
    parse_people_detections_csv(text, "d.csv");
  } catch (const ParseError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(PeopleDetections, BadInputNamesFileLineAndWhat) {
  EXPECT_NE(error_of("t,x,z\n1,2,3\n").find("d.csv:1"), std::string::npos) << error_of("t,x,z\n1,2,3\n");
  EXPECT_NE(error_of("t,x,z\n1,2,3\n").find("t, x and y"), std::string::npos);
  EXPECT_NE(error_of("1,2,3\n1,2\n").find("d.csv:2"), std::string::npos);
  EXPECT_NE(error_of("1,2,3\n1,2\n").find("expected 3"), std::string::npos);
  EXPECT_NE(error_of("1,2,3\n\n1,nan,3\n").find("d.csv:3"), std::string::npos);
  EXPECT_NE(error_of("1,2,3\n\n1,nan,3\n").find("x is not a finite number"), std::string::npos);
  ResourceLimits limits;
  limits.max_elements = 1;
  EXPECT_THROW(parse_people_detections_csv("1,2,3\n4,5,6\n", "d.csv", limits), ParseError);
}

}  // namespace
}  // namespace semmap
