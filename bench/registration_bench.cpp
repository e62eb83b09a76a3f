// D2D-NDT (semmap) beside PCL's NormalDistributionsTransform on the real scan pairs of
// ../shared/data/scans. Both methods get the same 0.2 m voxel-filtered clouds (pcl::VoxelGrid, one
// centroid per occupied voxel); times are the best of 5 runs without file I/O (each run includes
// building the method's grids).
//
// --upstream-filter: filter as the upstream benchmark behind the data README's "17,249 / 17,518
// points" instead: fast_gicp's gicp_align (src/align.cpp), pcl::ApproximateVoxelGrid with a 0.1 m
// leaf (not 0.2 m), which reproduces fast_gicp's README counts exactly: 17,518 / 17,249 points.
// (Later align.cpp versions also drop points within ~3 cm of the origin first: 17,334 / 17,047.)

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <string_view>

// PCL's NDT template (JacobiSVD inside it) trips GCC 12's -Wmaybe-uninitialized: a false positive
// in third-party headers, silenced for this benchmark only.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <pcl/filters/approximate_voxel_grid.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/io/pcd_io.h>
#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_types.h>
#include <pcl/registration/ndt.h>

#include "semmap/registration/d2d_registration.hpp"

namespace {

using Cloud = pcl::PointCloud<pcl::PointXYZ>;
constexpr double kPi = 3.14159265358979323846;
constexpr int kRuns = 5;

bool g_upstream_filter = false;  // --upstream-filter

Cloud::Ptr load_filtered(const std::string& path) {
  Cloud::Ptr raw(new Cloud);
  if (pcl::io::loadPCDFile(path, *raw) != 0) return nullptr;
  Cloud::Ptr out(new Cloud);
  if (g_upstream_filter) {
    // ApproximateVoxelGrid averages the points of a voxel in one slot of a small hash table (512
    // slots); when another voxel claims the slot the partial centroid is emitted, so a voxel the scan
    // revisits later yields a second point: ~10% more points than an exact grid of the same leaf.
    pcl::ApproximateVoxelGrid<pcl::PointXYZ> avg;
    avg.setLeafSize(0.1f, 0.1f, 0.1f);
    avg.setInputCloud(raw);
    avg.filter(*out);
    return out;
  }
  pcl::VoxelGrid<pcl::PointXYZ> vg;
  vg.setLeafSize(0.2f, 0.2f, 0.2f);
  vg.setInputCloud(raw);
  vg.filter(*out);
  return out;
}

const char* filter_name() { return g_upstream_filter ? "approximate 0.1 m voxel (fast_gicp's)" : "0.2 m voxel"; }

semmap::PointCloud to_semmap(const Cloud& c) {
  semmap::PointCloud out;
  out.points.reserve(c.size());
  for (const auto& p : c.points) out.points.emplace_back(p.x, p.y, p.z);
  return out;
}

double now_ms() {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// Mean squared nearest-neighbour distance of the transformed source to the target (PCL's fitness).
double fitness(const Cloud::Ptr& source, const Cloud::Ptr& target, const Eigen::Matrix4f& T) {
  Cloud moved;
  pcl::transformPointCloud(*source, moved, T);
  pcl::KdTreeFLANN<pcl::PointXYZ> tree;
  tree.setInputCloud(target);
  std::vector<int> idx(1);
  std::vector<float> d2(1);
  double sum = 0.0;
  std::size_t n = 0;
  for (const auto& p : moved.points)
    if (tree.nearestKSearch(p, 1, idx, d2) > 0) {
      sum += d2[0];
      ++n;
    }
  return n ? sum / static_cast<double>(n) : std::numeric_limits<double>::quiet_NaN();
}

struct Run {
  double ms = 0.0;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  bool converged = false;
  int iterations = 0;
  double score = 0.0;
};

Run run_pcl(const Cloud::Ptr& source, const Cloud::Ptr& target, const Eigen::Isometry3d& init, double epsilon = 0.01) {
  Run best;
  best.ms = std::numeric_limits<double>::infinity();
  for (int i = 0; i < kRuns; ++i) {
    const double t0 = now_ms();
    pcl::NormalDistributionsTransform<pcl::PointXYZ, pcl::PointXYZ> ndt;
    ndt.setTransformationEpsilon(epsilon);
    ndt.setStepSize(0.1);
    ndt.setResolution(1.0f);
    ndt.setMaximumIterations(35);
    ndt.setInputSource(source);
    ndt.setInputTarget(target);
    Cloud out;
    ndt.align(out, init.matrix().cast<float>());
    const double ms = now_ms() - t0;
    if (ms < best.ms) {
      best.ms = ms;
      best.T = Eigen::Isometry3d(ndt.getFinalTransformation().cast<double>());
      best.converged = ndt.hasConverged();
      best.iterations = ndt.getFinalNumIteration();
    }
  }
  return best;
}

Run run_semmap(const semmap::PointCloud& source, const semmap::PointCloud& target, const Eigen::Isometry3d& init,
               const semmap::RegistrationOptions& options) {
  Run best;
  best.ms = std::numeric_limits<double>::infinity();
  for (int i = 0; i < kRuns; ++i) {
    const double t0 = now_ms();
    const semmap::RegistrationResult r = semmap::register_d2d(source, target, init, options);
    const double ms = now_ms() - t0;
    if (ms < best.ms) {
      best.ms = ms;
      best.T = r.T_target_source;
      best.converged = r.converged;
      best.iterations = r.iterations;
      best.score = r.score;
    }
  }
  return best;
}

double t_err(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) { return (a.translation() - b.translation()).norm(); }
double r_err_deg(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle() * 180.0 / kPi;
}

}  // namespace

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    if (std::string_view(argv[i]) == "--upstream-filter") {
      g_upstream_filter = true;
    } else {
      std::printf("usage: registration_bench [--upstream-filter]\n");
      return 2;
    }
  }
  const std::filesystem::path data = std::filesystem::path(SEMMAP_SOURCE_DIR) / ".." / "shared" / "data" / "scans";
  if (!std::filesystem::exists(data / "velodyne_pair" / "source.pcd")) {
    std::printf("registration_bench: skipped, real data absent (%s not found)\n", data.string().c_str());
    return 0;
  }
  semmap::RegistrationOptions options;  // defaults: resolutions {2, 1, 0.5} m

  // velodyne_pair
  {
    const auto dir = data / "velodyne_pair";
    const Cloud::Ptr src = load_filtered((dir / "source.pcd").string());
    const Cloud::Ptr tgt = load_filtered((dir / "target.pcd").string());
    if (!src || !tgt) {
      std::printf("cannot read velodyne_pair\n");
      return 1;
    }
    Eigen::Matrix4d m;
    std::ifstream in(dir / "T_target_source.small_gicp.txt");
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) in >> m(i, j);
    const Eigen::Isometry3d T_ref(m);
    // The second upstream reference: the two disagree by about as much as the methods do.
    std::ifstream in_fast(dir / "T_target_source.fast_gicp.txt");
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) in_fast >> m(i, j);
    const Eigen::Isometry3d T_ref_fast(m);
    const Run p = run_pcl(src, tgt, Eigen::Isometry3d::Identity());
    const Run p2 = run_pcl(src, tgt, Eigen::Isometry3d::Identity(), 1e-4);
    const Run s = run_semmap(to_semmap(*src), to_semmap(*tgt), Eigen::Isometry3d::Identity(), options);
    std::printf("### velodyne_pair (%s: source %zu, target %zu points; from identity; reference small_gicp)\n\n",
                filter_name(), src->size(), tgt->size());
    std::printf("| method | time ms | translation error m | rotation error deg | converged | iterations | fitness m^2 "
                "| vs fast_gicp reference m / deg |\n");
    std::printf("|---|---|---|---|---|---|---|---|\n");
    const auto row = [&](const char* name, const Run& r) {
      std::printf("| %s | %.1f | %.4f | %.3f | %s | %d | %.4f | %.4f / %.3f |\n", name, r.ms, t_err(r.T, T_ref),
                  r_err_deg(r.T, T_ref), r.converged ? "yes" : "no", r.iterations,
                  fitness(src, tgt, r.T.matrix().cast<float>()), t_err(r.T, T_ref_fast), r_err_deg(r.T, T_ref_fast));
    };
    row("pcl::NDT (res 1.0, step 0.1, eps 0.01, max 35)", p);
    row("pcl::NDT, same but eps 1e-4", p2);
    row("semmap D2D-NDT (res 2, 1, 0.5)", s);
    std::printf("\nreference small_gicp vs fast_gicp: %.4f m, %.3f deg\n", t_err(T_ref, T_ref_fast),
                r_err_deg(T_ref, T_ref_fast));
    std::printf("speed-up semmap vs PCL: %.1fx (eps 0.01, stops after %d iteration(s)), %.1fx (eps 1e-4, converged)\n\n",
                p.ms / s.ms, p.iterations, p2.ms / s.ms);
  }
  // room_pair
  {
    const auto dir = data / "room_pair";
    const Cloud::Ptr src = load_filtered((dir / "room_scan2.pcd").string());
    const Cloud::Ptr tgt = load_filtered((dir / "room_scan1.pcd").string());
    if (!src || !tgt) {
      std::printf("cannot read room_pair\n");
      return 1;
    }
    Eigen::Isometry3d init = Eigen::Isometry3d::Identity();
    init.linear() = Eigen::AngleAxisd(0.6931, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    init.translation() = Eigen::Vector3d(1.79387, 0.720047, 0.0);
    const Run p = run_pcl(src, tgt, init);
    const Run p2 = run_pcl(src, tgt, init, 1e-4);
    const Run s = run_semmap(to_semmap(*src), to_semmap(*tgt), init, options);
    std::printf("### room_pair (room_scan2 -> room_scan1, %s: %zu / %zu points; tutorial initial guess; no reference)\n\n",
                filter_name(), src->size(), tgt->size());
    std::printf("| method | time ms | fitness m^2 | D2D score | converged | iterations |\n");
    std::printf("|---|---|---|---|---|---|\n");
    std::printf("| pcl::NDT (eps 0.01, the tutorial's) | %.1f | %.4f | - | %s | %d |\n", p.ms,
                fitness(src, tgt, p.T.matrix().cast<float>()), p.converged ? "yes" : "no", p.iterations);
    std::printf("| pcl::NDT, same but eps 1e-4 | %.1f | %.4f | - | %s | %d |\n", p2.ms,
                fitness(src, tgt, p2.T.matrix().cast<float>()), p2.converged ? "yes" : "no", p2.iterations);
    std::printf("| semmap D2D-NDT | %.1f | %.4f | %.1f | %s | %d |\n", s.ms, fitness(src, tgt, s.T.matrix().cast<float>()),
                s.score, s.converged ? "yes" : "no", s.iterations);
    std::printf("\ndifference semmap vs PCL eps 0.01: %.4f m, %.3f deg; speed-up %.1fx\n", t_err(s.T, p.T),
                r_err_deg(s.T, p.T), p.ms / s.ms);
    std::printf("difference semmap vs PCL eps 1e-4: %.4f m, %.3f deg; speed-up %.1fx\n", t_err(s.T, p2.T),
                r_err_deg(s.T, p2.T), p2.ms / s.ms);
  }
  return 0;
}

#pragma GCC diagnostic pop
