// Shelf detection on a 10-million-point map, on one core, with PCL beside semmap's dominant step.
//
// The map: the coop_like warehouse (config/worlds/coop_like.yaml, default lidar and seed) simulated
// along its whole route, every --every'th scan (default 12) at its true pose, 0.5-60 m, raw: no
// voxel filter, so the map is as dense as accumulated scans are (about 10.3 M points). The
// simulator is not timed. The process is pinned to one CPU (sched_setaffinity).
//
// Timed: semmap::shelves::detect_shelves on that cloud with config/sites/coop.yaml (everything:
// NaN check, the 5 cm voxel filter, floor, band, local shapes and votes, poles, racks, lattices,
// slots), best of --repeat runs; its slots are scored against the simulator's pick-slots as a
// check that the run did the real work.
//
// Peer, on the local-shape step (the per-point neighbourhood covariance and eigen-decomposition,
// most of the detector's time): the same band points (after the detector's voxel filter and
// floor band) through PCL as a user would write it - pcl::KdTreeFLANN::radiusSearch(r = 0.35 m),
// pcl::computeMeanAndCovarianceMatrix, pcl::eigen33 - beside semmap's classify_shapes (radius
// grid + the same covariance and eigen-decomposition, plus the seed's Gaussian votes, which PCL's
// side does not do). PCL's side includes its k-d tree build; semmap's its grid build.
//
// Options: --every N, --repeat N, --duration S (0: the whole route).

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <pcl/common/centroid.h>
#include <pcl/common/eigen.h>
#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_types.h>

#include "pin_cpu.hpp"
#include "semmap/core/cloud_filters.hpp"
#include "semmap/shelves/pole_detection.hpp"
#include "semmap/shelves/shape_classification.hpp"
#include "semmap/shelves/shelf_detector.hpp"
#include "semmap/shelves/site_profile.hpp"
#include "semmap/shelves/slot_evaluation.hpp"
#include "semmap/sim/simulation.hpp"
#include "semmap/sim/world.hpp"

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// PCL's way to the same per-point shape: the fraction of points whose neighbourhood is a vertical
// line is returned so that the work cannot be optimised away and can be compared with semmap's.
std::size_t pcl_vertical_lines(const std::vector<Eigen::Vector3f>& points, double radius_m, double line_threshold) {
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  cloud->reserve(points.size());
  for (const auto& p : points) cloud->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  pcl::KdTreeFLANN<pcl::PointXYZ> tree;
  tree.setInputCloud(cloud);
  std::vector<int> indices;
  std::vector<float> distances;
  std::size_t lines = 0;
  for (std::size_t i = 0; i < cloud->size(); ++i) {
    if (tree.radiusSearch((*cloud)[i], radius_m, indices, distances) < 5) continue;
    Eigen::Matrix3f covariance;
    Eigen::Vector4f centroid;
    pcl::computeMeanAndCovarianceMatrix(*cloud, indices, covariance, centroid);
    Eigen::Vector3f values;
    Eigen::Matrix3f vectors;
    pcl::eigen33(covariance, vectors, values);  // ascending
    if (values(2) <= 0 || values(1) / values(2) >= line_threshold) continue;
    const Eigen::Vector3f e3 = vectors.col(2);
    if (std::abs(e3.z()) > 2 * std::abs(e3.x()) && std::abs(e3.z()) > 2 * std::abs(e3.y())) ++lines;
  }
  return lines;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"shelves_bench: shelf detection on a 10-million-point map, PCL beside the local-shape step"};
  int every = 12, repeat = 2;
  double duration_s = 0.0;
  app.add_option("--every", every, "every N'th scan into the map")->capture_default_str();
  app.add_option("--repeat", repeat, "best of N timings")->capture_default_str();
  app.add_option("--duration", duration_s, "simulated seconds (0: the whole route)")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  using namespace semmap;
  const auto cpu = bench::pin_to_current_cpu();
  std::printf("pinned to CPU %s\n", cpu ? std::to_string(*cpu).c_str() : "(none: unpinned)");

  const sim::BuiltWorld world = sim::build_world(sim::read_world(std::string(SEMMAP_SOURCE_DIR) + "/config/worlds/coop_like.yaml"));
  sim::SimulationOptions sim_options;
  sim_options.duration_s = duration_s;
  sim::Simulation simulation(world, sim_options);
  PointCloud map;
  map.frame_id = "map";
  const auto sim_start = Clock::now();
  for (std::size_t i = 0; i < simulation.step_count(); ++i) {
    const sim::RobotFrame frame = simulation.step(i).front();
    if (i % static_cast<std::size_t>(every) != 0) continue;
    append(map, transformed(crop_range(frame.scan, 0.5, 60.0), frame.T_map_sensor, "map"));
  }
  map.intensity.clear();
  std::printf("map: coop_like, %zu scans of %zu (every %d), %zu points (simulated in %.0f s, not timed)\n",
              (simulation.step_count() + every - 1) / every, simulation.step_count(), every, map.size(), seconds_since(sim_start));

  const shelves::SiteProfile site = shelves::read_site_profile(std::string(SEMMAP_SOURCE_DIR) + "/config/sites/coop.yaml");
  double best_s = 1e30;
  shelves::ShelfDetection detection;
  for (int k = 0; k < repeat; ++k) {
    const auto t = Clock::now();
    detection = shelves::detect_shelves(map, site.options);
    best_s = std::min(best_s, seconds_since(t));
  }
  std::vector<PickSlot> truth(world.pick_slots.begin(), world.pick_slots.end());
  const shelves::SlotEvaluation e = shelves::evaluate_slots(detection.slots, truth, shelves::SlotEvaluationOptions{});
  std::printf("\n| step | points | semmap s | PCL s | PCL / semmap |\n|---|---|---|---|---|\n");
  std::printf("| detect_shelves (all of it) | %zu | %.2f | | |\n", map.size(), best_s);

  // The local-shape step alone on the detector's band points.
  const PointCloud filtered = voxel_filter(map, site.options.voxel_m);
  const shelves::PoleDetection poles = shelves::detect_poles(filtered.points, site.options.poles);
  double semmap_s = 1e30, pcl_s = 1e30;
  std::size_t semmap_lines = 0, pcl_lines = 0;
  for (int k = 0; k < repeat; ++k) {
    auto t = Clock::now();
    const std::vector<shelves::ShapeClass> classes = shelves::classify_shapes(poles.band, site.options.poles.shape);
    semmap_s = std::min(semmap_s, seconds_since(t));
    semmap_lines = static_cast<std::size_t>(std::count(classes.begin(), classes.end(), shelves::ShapeClass::kPole));
    t = Clock::now();
    pcl_lines = pcl_vertical_lines(poles.band, site.options.poles.shape.radius_m, site.options.poles.shape.line_threshold);
    pcl_s = std::min(pcl_s, seconds_since(t));
  }
  std::printf("| local shapes of the band points | %zu | %.2f | %.2f | %.1fx |\n", poles.band.size(), semmap_s, pcl_s, pcl_s / semmap_s);
  std::printf("\nsemmap: %zu racks, %zu slots, TP %zu FP %zu FN %zu, F1 %.3f; %zu pole points after the votes; PCL (no votes): %zu points "
              "with a vertical-line neighbourhood\n",
              detection.racks.size(), detection.slots.size(), e.true_positives, e.false_positives, e.false_negatives, e.f1,
              semmap_lines, pcl_lines);
  return 0;
}
