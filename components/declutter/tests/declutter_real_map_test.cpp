// ROSE on the real Arla warehouse map (../shared/data, skipped when absent).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "semmap/core/map_server.hpp"
#include "semmap/declutter/declutter.hpp"

namespace semmap::declutter {
namespace {

std::string shared_data_dir() {
  const std::string dir = std::string(SEMMAP_SOURCE_DIR) + "/../shared/data";
  return std::ifstream(dir + "/README.md").good() ? dir : "";
}

double axis_error_deg(double a_rad, double b_rad) {
  double d = std::fmod(std::abs(a_rad - b_rad), M_PI);
  d = std::min(d, M_PI - d);
  return d * 180.0 / M_PI;
}

// Arla is a rectilinear hall (walls and rack pillars along the image axes). Its YAML's
// occupied_thresh 0.35 makes the grey background occupied (docs/formats.md), so it is read with
// map_saver's 0.65: then the 9861 white cells (walls, pillars) are the occupied ones.
// Measured: directions 89.9 and 179.5 deg, threshold 0.085, 46.5 % removed (mostly isolated
// pillars and scan fringes, whose spectrum does not lie in the bands).
TEST(DeclutterRealMap, ArlaWarehouseIsRectilinear) {
  const std::string data = shared_data_dir();
  if (data.empty()) GTEST_SKIP() << "../shared/data is absent: this test reads a real map that is not part of the repository";
  const std::string yaml = data + "/maps/arla_warehouse/arla_state.yaml";
  std::ifstream in(yaml);
  std::stringstream text;
  text << in.rdbuf();
  MapMetadata metadata = parse_map_metadata(text.str(), yaml);
  metadata.occupied_thresh = 0.65;
  const OccupancyGrid grid = to_occupancy_grid(read_map_image(metadata.image_path), metadata);
  ASSERT_EQ(grid.width, 1351);
  ASSERT_EQ(grid.height, 2017);

  RoseOptions automatic;  // the mixture on a real map (the default is the fixed filter_level)
  automatic.automatic_threshold = true;
  const DeclutterResult r = declutter(grid, automatic);
  ASSERT_EQ(r.status, DeclutterStatus::kOk);
  EXPECT_EQ(r.occupied_cells, 9861u);
  ASSERT_EQ(r.directions_rad.size(), 2u);
  double to_x = 180, to_y = 180;
  for (double d : r.directions_rad) {
    to_x = std::min(to_x, axis_error_deg(d, 0));
    to_y = std::min(to_y, axis_error_deg(d, M_PI / 2));
  }
  EXPECT_LT(to_x, 1.0);
  EXPECT_LT(to_y, 1.0);
  EXPECT_TRUE(r.threshold_between_means);
  const double removed_share = double(r.removed_cells) / double(r.occupied_cells);
  // Neither nothing nor everything: the mixture splits the scores in two real groups.
  EXPECT_GT(removed_share, 0.2);
  EXPECT_LT(removed_share, 0.7);
  std::printf("[ measured ] arla: directions %.2f %.2f deg, threshold %.3f, removed %.1f %%, %.0f ms\n",
              r.directions_rad[0] * 180 / M_PI, r.directions_rad[1] * 180 / M_PI, r.threshold, 100 * removed_share,
              r.timings.total_ms);
}

}  // namespace
}  // namespace semmap::declutter
