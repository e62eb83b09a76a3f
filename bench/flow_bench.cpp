// CLiFF-map of THÖR1 beside the reference map built from the same scene
// (../shared/data/pedestrians/thor1: tracks.csv and reference_cliff.csv, made with the reference
// implementation on a 0.5 m lattice).
//
// semmap's lattice is lined up with the reference's (its first location is a lattice node), so
// each semmap location with a mixture is matched to the reference location within half a grid
// step in x and y. Per matched location: the angle between semmap's strongest component and the
// reference's strongest. Printed: mean, median, share within 30 deg, matched locations, runtime
// (best of --repeat builds; reading the files is not timed).
//
// Context beside it, on the same matched locations: the angle between the reference's strongest
// component and the plain circular mean heading of the moving observations within the radius (what
// a map without a mixture would say), and between the reference and itself with its second
// component taken when the weights are within 0.1 (how ambiguous the strongest is there); and
// semmap's strongest against the nearest reference component of weight >= 0.2.
//
// Options: --tracks, --reference, --grid, --radius, --repeat, --png (semmap's map drawn),
// --reference-png (the reference drawn the same way), --out (semmap's CSV).

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "semmap/core/people_tracks.hpp"
#include "semmap/flow/build_cliff_map.hpp"
#include "semmap/flow/cliff_map.hpp"
#include "semmap/flow/cliff_render.hpp"

namespace {

using semmap::flow::CliffLocation;
using semmap::flow::CliffMap;

double angle_deg(double a, double b) { return std::abs(std::remainder(a - b, 2.0 * M_PI)) * 180.0 / M_PI; }

const CliffLocation* match(const CliffMap& reference, const Eigen::Vector2d& p, double grid) {
  const CliffLocation* best = nullptr;
  double best_d = 1e300;
  for (const CliffLocation& r : reference.locations) {
    const Eigen::Vector2d d = r.position_m - p;
    if (std::abs(d.x()) > grid / 2 + 1e-9 || std::abs(d.y()) > grid / 2 + 1e-9) continue;
    if (d.norm() < best_d) {
      best_d = d.norm();
      best = &r;
    }
  }
  return best;
}

struct Stats {
  std::vector<double> angles;
  void print(const char* what) const {
    std::vector<double> a = angles;
    std::sort(a.begin(), a.end());
    double mean = 0.0;
    std::size_t within = 0;
    for (double v : a) {
      mean += v / static_cast<double>(a.size());
      within += v <= 30.0;
    }
    const double median = a.empty() ? 0.0 : (a.size() % 2 ? a[a.size() / 2] : 0.5 * (a[a.size() / 2 - 1] + a[a.size() / 2]));
    std::printf("%-46s mean %6.1f deg  median %6.1f deg  within 30 deg %5.1f %%  (%zu locations)\n", what, mean, median,
                a.empty() ? 0.0 : 100.0 * static_cast<double>(within) / static_cast<double>(a.size()), a.size());
  }
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("CLiFF-map of THÖR1 beside the reference implementation's");
  std::string data = std::string(SEMMAP_SOURCE_DIR) + "/../shared/data/pedestrians/thor1";
  std::string tracks_path = data + "/tracks.csv", reference_path = data + "/reference_cliff.csv";
  std::string png, reference_png, out;
  double grid = 0.5, radius = 0.5;
  int repeat = 3;
  app.add_option("--tracks", tracks_path)->capture_default_str();
  app.add_option("--reference", reference_path)->capture_default_str();
  app.add_option("--grid", grid)->capture_default_str();
  app.add_option("--radius", radius)->capture_default_str();
  app.add_option("--repeat", repeat)->capture_default_str();
  app.add_option("--png", png);
  app.add_option("--reference-png", reference_png);
  app.add_option("--out", out);
  CLI11_PARSE(app, argc, argv);

  try {
    const std::vector<semmap::PersonObservation> people = semmap::read_thor_csv(tracks_path);
    const CliffMap reference = semmap::flow::read_cliff_csv(reference_path);
    if (reference.locations.empty()) {
      std::fprintf(stderr, "%s: no locations\n", reference_path.c_str());
      return 2;
    }
    semmap::flow::CliffOptions options;
    options.grid_m = grid;
    options.radius_m = radius;
    options.grid_origin_x_m = reference.locations.front().position_m.x();
    options.grid_origin_y_m = reference.locations.front().position_m.y();
    semmap::flow::CliffBuild build;
    double best_ms = 1e300;
    for (int i = 0; i < std::max(repeat, 1); ++i) {
      const auto t0 = std::chrono::steady_clock::now();
      build = semmap::flow::build_cliff_map(people, options);
      best_ms = std::min(best_ms, std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    }
    std::printf("THÖR1: %zu observations (%zu moving), grid %.2f m, radius %.2f m\n", build.observations_used,
                build.observations_moving, grid, radius);
    std::printf("semmap: %zu locations (%zu components); reference: %zu locations (%zu components); build %.1f ms (best of %d)\n",
                build.map.locations.size(), build.map.component_count(), reference.locations.size(),
                reference.component_count(), best_ms, repeat);
    for (const auto& n : build.notes) std::printf("note: %s\n", n.c_str());

    Stats ours, ours_axis, any_major, plain_mean, ours_vs_mean, reference_ambiguity;
    std::size_t semmap_only = 0;
    for (const CliffLocation& l : build.map.locations) {
      const auto* s = l.strongest();
      if (s == nullptr) continue;
      const CliffLocation* r = match(reference, l.position_m, grid);
      if (r == nullptr || r->strongest() == nullptr) {
        ++semmap_only;
        continue;
      }
      const double ref_heading = r->strongest()->heading_rad;
      ours.angles.push_back(angle_deg(s->heading_rad, ref_heading));
      // The corridor's axis, whichever way along it is stronger: in a two-way corridor the
      // strongest direction flips with a few more walkers one way.
      ours_axis.angles.push_back(std::min(ours.angles.back(), 180.0 - ours.angles.back()));
      double sx = 0.0, sy = 0.0;
      for (const auto& o : people) {
        if (o.speed_mps < options.still_speed_mps || (Eigen::Vector2d(o.x_m, o.y_m) - l.position_m).norm() > radius) continue;
        sx += std::cos(o.heading_rad);
        sy += std::sin(o.heading_rad);
      }
      plain_mean.angles.push_back(angle_deg(std::atan2(sy, sx), ref_heading));
      ours_vs_mean.angles.push_back(angle_deg(std::atan2(sy, sx), s->heading_rad));
      double nearest_major = 180.0;
      for (const auto& c : r->components) {
        if (c.weight >= 0.2) nearest_major = std::min(nearest_major, angle_deg(s->heading_rad, c.heading_rad));
      }
      any_major.angles.push_back(nearest_major);
      double alt = ref_heading;
      if (r->components.size() > 1 && r->components[0].weight - r->components[1].weight < 0.1) alt = r->components[1].heading_rad;
      reference_ambiguity.angles.push_back(angle_deg(alt, ref_heading));
    }
    ours.print("semmap strongest vs reference strongest");
    ours_axis.print("  the same, as axes (mod 180 deg)");
    any_major.print("semmap strongest vs nearest reference w>=0.2");
    plain_mean.print("circular mean of the observations vs reference");
    ours_vs_mean.print("circular mean of the observations vs semmap");
    reference_ambiguity.print("reference: 2nd if within 0.1 weight vs 1st");
    std::printf("semmap locations with a mixture and no reference location: %zu\n", semmap_only);

    if (!out.empty()) semmap::flow::write_cliff_csv(out, build.map);
    semmap::flow::CliffRenderOptions render;
    if (!png.empty()) {
      render.title = "semmap flow: THOR1";
      semmap::flow::write_cliff_png(png, build.map, render);
    }
    if (!reference_png.empty()) {
      render.title = "reference CLiFF-map: THOR1";
      semmap::flow::write_cliff_png(reference_png, reference, render);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "flow_bench: %s\n", e.what());
    return 1;
  }
  return 0;
}
