// semmap declutter as a user runs it: a synthetic rectilinear hall with clutter blobs in, the
// decluttered map, score, removed.png and rose.json out; and what it says about bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "process_harness.hpp"
#include "semmap/core/map_server.hpp"

namespace semmap::testing {
namespace {

using nlohmann::json;

// A 30 x 20 m hall at 0.05 m with origin (-3, 2): outer walls, 5 long interior walls along x and
// one along y, and 40 clutter discs (r 0.2 m) in the free space, 1 m from any wall.
struct Hall {
  OccupancyGrid grid;
  std::vector<std::uint8_t> is_clutter;
};

Hall make_hall() {
  Hall h;
  OccupancyGrid& g = h.grid;
  g.width = 600;
  g.height = 400;
  g.resolution_m = 0.05;
  g.origin_x_m = -3;
  g.origin_y_m = 2;
  g.cells.assign(600 * 400, OccupancyGrid::kFree);
  h.is_clutter.assign(g.cells.size(), 0);
  const auto wall = [&](int x, int y) {
    return x < 3 || y < 3 || x >= 597 || y >= 397 || (x > 40 && x < 560 && (y % 60) < 3) || (x >= 300 && x < 303 && y > 200);
  };
  for (int y = 0; y < 400; ++y) {
    for (int x = 0; x < 600; ++x) {
      if (wall(x, y)) g.at(x, y) = OccupancyGrid::kOccupied;
    }
  }
  unsigned state = 12345;
  const auto next = [&](int n) {
    state = state * 1103515245u + 12345u;
    return static_cast<int>((state >> 8) % static_cast<unsigned>(n));
  };
  for (int placed = 0; placed < 40;) {
    const int cx = 30 + next(540), cy = 30 + next(340);
    bool near = false;
    for (int dy = -20; dy <= 20 && !near; ++dy) {
      for (int dx = -20; dx <= 20 && !near; ++dx) near = wall(cx + dx, cy + dy);
    }
    if (near) continue;
    ++placed;
    for (int dy = -4; dy <= 4; ++dy) {
      for (int dx = -4; dx <= 4; ++dx) {
        if (dx * dx + dy * dy > 16) continue;
        g.at(cx + dx, cy + dy) = OccupancyGrid::kOccupied;
        h.is_clutter[g.index(cx + dx, cy + dy)] = 1;
      }
    }
  }
  return h;
}

double axis_error_deg(double a_deg, double b_deg) {
  const double d = std::fmod(std::abs(a_deg - b_deg), 180.0);
  return std::min(d, 180.0 - d);
}

TEST(DeclutterTool, WritesTheDeclutteredMapScoreAndSummary) {
  const std::string dir = make_temp_dir("declutter_tool");
  const Hall hall = make_hall();
  write_map_server(dir + "/hall.yaml", hall.grid);
  const ToolRun run = run_semmap({"declutter", dir + "/hall.yaml", "--out", dir + "/out"}, dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("threshold"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("(fixed)"), std::string::npos) << run.out;  // filter_level 0.18 by default

  const json rose = json::parse(read_file(dir + "/out/rose.json"));
  ASSERT_EQ(rose.at("directions_rad").size(), 2u) << rose.dump();
  double to_x = 180, to_y = 180;
  for (const json& d : rose.at("directions_deg")) {
    to_x = std::min(to_x, axis_error_deg(d.get<double>(), 0));
    to_y = std::min(to_y, axis_error_deg(d.get<double>(), 90));
  }
  EXPECT_LT(to_x, 0.5);
  EXPECT_LT(to_y, 0.5);
  EXPECT_EQ(rose.at("threshold_automatic"), false);
  EXPECT_EQ(rose.at("threshold"), 0.18);
  const double threshold = rose.at("threshold").get<double>();

  // --threshold auto: the Gaussian mixture's threshold, strictly inside (0, 1).
  const ToolRun automatic = run_semmap({"declutter", dir + "/hall.yaml", "--out", dir + "/auto", "--threshold", "auto"}, dir);
  ASSERT_EQ(automatic.exit_code, 0) << automatic.err;
  EXPECT_NE(automatic.out.find("(automatic)"), std::string::npos) << automatic.out;
  const json rose_auto = json::parse(read_file(dir + "/auto/rose.json"));
  EXPECT_EQ(rose_auto.at("threshold_automatic"), true);
  EXPECT_GT(rose_auto.at("threshold").get<double>(), 0.0);
  EXPECT_LT(rose_auto.at("threshold").get<double>(), 1.0);

  // Same geometry; removed cells are occupied cells made free, as many as rose.json says.
  const OccupancyGrid out = read_map_server_yaml(dir + "/out/decluttered.yaml");
  ASSERT_EQ(out.width, hall.grid.width);
  ASSERT_EQ(out.height, hall.grid.height);
  EXPECT_EQ(out.resolution_m, hall.grid.resolution_m);
  EXPECT_EQ(out.origin_x_m, hall.grid.origin_x_m);
  EXPECT_EQ(out.origin_y_m, hall.grid.origin_y_m);
  std::size_t occupied = 0, removed = 0, clutter = 0, clutter_removed = 0, other_changes = 0, wall_middle_removed = 0;
  for (int y = 0; y < out.height; ++y) {
    for (int x = 120; x < 480; ++x) {  // the interior walls along x, 4 m and more from their ends
      wall_middle_removed += y % 60 < 3 && y > 3 && out.at(x, y) == OccupancyGrid::kFree;
    }
  }
  for (std::size_t i = 0; i < out.cells.size(); ++i) {
    const bool was = hall.grid.cells[i] == OccupancyGrid::kOccupied;
    occupied += was;
    const bool gone = was && out.cells[i] == OccupancyGrid::kFree;
    removed += gone;
    other_changes += !was && out.cells[i] != hall.grid.cells[i];
    clutter += hall.is_clutter[i];
    clutter_removed += hall.is_clutter[i] && gone;
  }
  EXPECT_EQ(other_changes, 0u);
  EXPECT_EQ(rose.at("occupied_cells").get<std::size_t>(), occupied);
  EXPECT_EQ(rose.at("removed_cells").get<std::size_t>(), removed);
  // Isolated discs have no share in the wall bands: nearly all go (measured: all of them).
  EXPECT_GT(double(clutter_removed), 0.9 * double(clutter));
  // The walls stay, except near their ends: the band (2.5 frequency cells of 600) reconstructs a
  // wall smoothed along its length over ~600 / 5 cells, so its last metres score low (measured:
  // 2649 wall cells removed, all but 9 within ~3 m of a wall end; the 9 lie on y = 120 under the
  // end of the cross wall, where the two bands' ringing cancels; see docs/methods/declutter.md).
  // 5 walls x 360 x 3 = 5400 middle cells: at most 1 % may go.
  EXPECT_LT(wall_middle_removed, 54u);
  EXPECT_LT(removed - clutter_removed, (occupied - clutter) / 3);

  // removed.png: the input map image with exactly the removed cells yellow.
  const MapImage png = read_map_image(dir + "/out/removed.png");
  ASSERT_EQ(png.width, hall.grid.width);
  ASSERT_EQ(png.height, hall.grid.height);
  ASSERT_EQ(png.channels, 3);
  std::size_t yellow = 0;
  for (std::size_t i = 0; i < png.samples.size(); i += 3) {
    yellow += png.samples[i] == 255 && png.samples[i + 1] == 255 && png.samples[i + 2] == 0;
  }
  EXPECT_EQ(yellow, removed);
  // score.pgm: 0 exactly off the occupied cells; scores below the threshold exactly where removed
  // (the 8-bit level rounds, so compare away from the threshold).
  const MapImage score = read_pgm(dir + "/out/score.pgm");
  ASSERT_EQ(score.width, hall.grid.width);
  ASSERT_EQ(score.height, hall.grid.height);
  std::size_t mismatches = 0;
  for (int y = 0; y < out.height; ++y) {
    for (int x = 0; x < out.width; ++x) {
      const std::uint16_t v = score.samples[static_cast<std::size_t>(out.height - 1 - y) * out.width + x];
      const std::size_t i = out.index(x, y);
      const bool was = hall.grid.cells[i] == OccupancyGrid::kOccupied;
      if (!was) {
        mismatches += v != 0;
        continue;
      }
      const double s = (v - 1) / 254.0;
      const bool gone = out.cells[i] == OccupancyGrid::kFree;
      if (std::abs(s - threshold) > 0.005) mismatches += gone != (s < threshold);
    }
  }
  EXPECT_EQ(mismatches, 0u);
  EXPECT_TRUE(std::filesystem::exists(dir + "/out/score.png"));

  // A fixed threshold is used as given.
  const ToolRun fixed = run_semmap({"declutter", dir + "/hall.yaml", "--out", dir + "/fixed", "--threshold", "0.3"}, dir);
  ASSERT_EQ(fixed.exit_code, 0) << fixed.err;
  const json rose_fixed = json::parse(read_file(dir + "/fixed/rose.json"));
  EXPECT_EQ(rose_fixed.at("threshold"), 0.3);
  EXPECT_EQ(rose_fixed.at("threshold_automatic"), false);
}

void write_map(const std::string& dir, const std::string& name, int w, int h, unsigned char value) {
  std::string pgm = "P5\n" + std::to_string(w) + " " + std::to_string(h) + "\n255\n";
  pgm.append(static_cast<std::size_t>(w) * static_cast<std::size_t>(h), static_cast<char>(value));
  write_file(dir + "/" + name + ".pgm", pgm);
  write_file(dir + "/" + name + ".yaml", "image: " + name +
                                             ".pgm\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\n"
                                             "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
}

TEST(DeclutterTool, BadInputGetsAClearMessageAndExitCode2) {
  const std::string dir = make_temp_dir("declutter_bad");
  write_map(dir, "unknown", 50, 40, 205);
  write_map(dir, "free", 50, 40, 254);
  write_file(dir + "/empty.pgm", "P5\n0 0\n255\n");
  write_file(dir + "/empty.yaml", "image: empty.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\n"
                                  "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
  write_file(dir + "/short.pgm", "P5\n50 40\n255\nabc");  // the image holds fewer pixels than its header says
  write_file(dir + "/short.yaml", "image: short.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\n"
                                  "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
  write_file(dir + "/noimage.yaml", "image: gone.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\n"
                                    "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
  write_file(dir + "/nores.yaml", "image: free.pgm\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n");

  const auto expect_rejected = [&](const std::vector<std::string>& args, const std::string& needle) {
    const ToolRun r = run_semmap(args, dir);
    EXPECT_EQ(r.exit_code, 2) << args[1] << ": " << r.err;
    EXPECT_NE(r.err.find(needle), std::string::npos) << "expected '" << needle << "' in: " << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir + "/out/rose.json")) << args[1];
  };
  expect_rejected({"declutter", dir + "/unknown.yaml", "--out", dir + "/out"}, "all unknown");
  expect_rejected({"declutter", dir + "/free.yaml", "--out", dir + "/out"}, "no occupied cells");
  expect_rejected({"declutter", dir + "/empty.yaml", "--out", dir + "/out"}, "empty.pgm");
  expect_rejected({"declutter", dir + "/short.yaml", "--out", dir + "/out"}, "short.pgm: truncated");
  expect_rejected({"declutter", dir + "/noimage.yaml", "--out", dir + "/out"}, "gone.pgm");
  expect_rejected({"declutter", dir + "/nores.yaml", "--out", dir + "/out"}, "resolution");
  expect_rejected({"declutter", dir + "/missing.yaml", "--out", dir + "/out"}, "missing.yaml");
  for (const std::string bad : {"x", "1.5", "-0.1", "nan", "0.3abc", ""}) {
    expect_rejected({"declutter", dir + "/free.yaml", "--out", dir + "/out", "--threshold", bad}, "--threshold");
  }
  expect_rejected({"declutter", dir + "/free.yaml", "--out", dir + "/out", "--occupied-thresh", "2"}, "--occupied-thresh");
}

}  // namespace
}  // namespace semmap::testing
