// The CLiFF-map CSV: exact round trip, errors that name file and line, and the reference file.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "flow_test_data.hpp"
#include "semmap/core/io_error.hpp"
#include "semmap/flow/cliff_map.hpp"

namespace semmap::flow {
namespace {

CliffMap sample_map() {
  CliffMap map;
  map.grid_m = 0.5;
  CliffLocation a;
  a.position_m = {-5.746, -4.643};
  a.p = 1.0 / 3.0;
  a.q = 0.9;
  CliffComponent c;
  c.weight = 0.7;
  c.heading_rad = 3.9736;
  c.speed_mps = 0.9864;
  c.covariance << 0.13359, 0.17457, 0.17457, 1.1367;
  a.components.push_back(c);
  c.weight = 0.3;
  c.heading_rad = 0.1;
  c.covariance << 0.01, -0.002, -0.002, 0.02;
  a.components.push_back(c);
  CliffLocation b = a;
  b.position_m = {-5.246, -4.643};
  b.p = 1.0;
  b.components.resize(1);
  b.components[0].weight = 1.0;
  map.locations = {a, b};
  return map;
}

std::string error_of(const std::string& text) {
  try {
    parse_cliff_csv(text, "m.csv");
  } catch (const ParseError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(CliffCsv, RoundTripIsExact) {
  const CliffMap map = sample_map();
  for (bool header : {false, true}) {
    const std::string text = format_cliff_csv(map, header);
    EXPECT_EQ(text.rfind(kCliffCsvHeader, 0) == 0, header);
    const CliffMap back = parse_cliff_csv(text, "m.csv");
    ASSERT_EQ(back.locations.size(), 2u);
    EXPECT_DOUBLE_EQ(back.grid_m, 0.5);
    for (std::size_t i = 0; i < 2; ++i) {
      const CliffLocation &x = map.locations[i], &y = back.locations[i];
      EXPECT_EQ(x.position_m, y.position_m);
      EXPECT_EQ(x.p, y.p);  // shortest exact form: bit-identical
      EXPECT_EQ(x.q, y.q);
      ASSERT_EQ(x.components.size(), y.components.size());
      for (std::size_t j = 0; j < x.components.size(); ++j) {
        EXPECT_EQ(x.components[j].weight, y.components[j].weight);
        EXPECT_EQ(x.components[j].heading_rad, y.components[j].heading_rad);
        EXPECT_EQ(x.components[j].speed_mps, y.components[j].speed_mps);
        EXPECT_EQ(x.components[j].covariance, y.components[j].covariance);
      }
    }
    EXPECT_EQ(format_cliff_csv(back, header), text);
  }
  const std::string path = (std::filesystem::temp_directory_path() / "semmap_cliff_roundtrip.csv").string();
  write_cliff_csv(path, map);
  EXPECT_EQ(read_cliff_csv(path).component_count(), 3u);
  std::filesystem::remove(path);
}

TEST(CliffCsv, ErrorsNameFileAndLine) {
  const std::string good = "0,0,1,1,0.1,0,0,0.1,1,1,1\n";
  EXPECT_EQ(error_of(good + "\n0,0,1\n"), "m.csv:3: expected 11 comma-separated values (" + std::string(kCliffCsvHeader) + "), got 3");
  EXPECT_EQ(error_of(good + "1,0,1,1,0.1,0,0,0.1,nan,1,1\n"), "m.csv:2: w is not a finite number: 'nan'");
  EXPECT_EQ(error_of(good + "1,0,1,1,0.1,0,0,0.1,1.5,1,1\n"), "m.csv:2: w must be in [0, 1], got '1.5'");
  EXPECT_EQ(parse_cliff_csv("0,0,1,1,0.1,0,0,0.1,1.0000000000000007,1,1\n", "m.csv").component_count(), 1u);
  EXPECT_EQ(error_of("x,y,th\n"), "m.csv:1: expected the header '" + std::string(kCliffCsvHeader) + "' or 11 numbers, got 'x,y,th'");
  EXPECT_EQ(error_of(good + "0,0,2,1,0.1,0,0,0.1,0.5,1,0.5\n"),
            "m.csv:2: motion_ratio and observation_ratio differ from line 1 of the same location (0, 0)");
  EXPECT_EQ(error_of("0,0,1,1,0,0,0,0.1,1,1,1\n"), "m.csv:1: the covariance's diagonal (cov1, cov4) must be positive, got '0', '0.1'");
  EXPECT_EQ(error_of("0,0,1,1,0.1,0.01,0.02,0.1,1,1,1\n"), "m.csv:1: the covariance is not symmetric: cov2 '0.01' != cov3 '0.02'");
  EXPECT_EQ(error_of("0,0,1,-1,0.1,0,0,0.1,1,1,1\n"), "m.csv:1: rho (the mean speed) is negative: '-1'");
  EXPECT_TRUE(parse_cliff_csv("", "m.csv").locations.empty());
  try {
    read_cliff_csv("/nonexistent/cliff.csv");
    FAIL();
  } catch (const ParseError& e) {
    EXPECT_EQ(std::string(e.what()), "/nonexistent/cliff.csv: cannot open the file: No such file or directory");
  }
}

TEST(CliffCsv, ReadsTheReferenceMap) {
  const std::string data = testing::shared_data_dir();
  if (data.empty()) GTEST_SKIP() << "../shared/data is absent: this test reads THÖR1's reference CLiFF-map";
  const CliffMap map = read_cliff_csv(data + "/pedestrians/thor1/reference_cliff.csv");
  EXPECT_EQ(map.component_count(), 527u);  // one row per component, no header
  EXPECT_EQ(map.locations.size(), 309u);
  EXPECT_NEAR(map.grid_m, 0.5, 1e-9);
  double max_p = 0.0;
  for (const CliffLocation& l : map.locations) {
    max_p = std::max(max_p, l.p);
    EXPECT_EQ(l.q, 1.0);  // the reference's motion_ratio is 1 throughout
    for (const CliffComponent& c : l.components) {
      EXPECT_GE(c.heading_rad, 0.0);
      EXPECT_LT(c.heading_rad, 2 * M_PI);
    }
  }
  EXPECT_EQ(max_p, 1.0);  // observation_ratio: relative to the busiest location
}

}  // namespace
}  // namespace semmap::flow
