// Place categorisation timing: NDT-histogram descriptor per scan (simulated VLP-16-like scans of
// the coop_like warehouse when a scans folder is given, else synthetic planes) and hierarchical
// k-means++ over 5,000 descriptors (the given scans' descriptors replicated with small jitter).
// With a simulator's scans folder (poses in SCANS_DIR/../poses.tum, scan NNNNNN at line NNNNNN) it
// also counts consecutive scans whose dominant wall direction, turned into the map frame by the
// pose's yaw, differs by more than 45 degrees (a 90 degree flip; docs/methods/places.md).
// Usage: places_bench [SCANS_DIR] [DELTA]   (docs/performance.md, "Places")
#include <algorithm>
#include <cmath>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "semmap/core/pcd.hpp"
#include "semmap/core/tum.hpp"
#include "semmap/places/ndt_histogram.hpp"
#include "semmap/places/place_hierarchy.hpp"

namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

semmap::PointCloud synthetic_scan(int variant) {
  semmap::PointCloud c;
  const double half_width = 1.5 + 0.5 * (variant % 5);
  for (double x = -15; x <= 15; x += 0.1) {
    for (double s = -half_width; s <= half_width; s += 0.1) c.points.emplace_back(float(x), float(s), -1.2f);
    for (double z = -1.2; z <= 2.8; z += 0.1) {
      c.points.emplace_back(float(x), float(-half_width), float(z));
      c.points.emplace_back(float(x), float(half_width), float(z));
    }
  }
  return c;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string dir = argc > 1 ? argv[1] : "";
  const double delta = argc > 2 ? std::stod(argv[2]) : 0.1;
  std::vector<semmap::PointCloud> scans;
  std::vector<std::string> files;
  if (!dir.empty()) {
    for (const auto& e : std::filesystem::directory_iterator(dir)) {
      if (e.path().extension() == ".pcd") files.push_back(e.path().string());
    }
    std::sort(files.begin(), files.end());
    for (const std::string& f : files) scans.push_back(semmap::read_pcd(f));
  } else {
    for (int i = 0; i < 50; ++i) scans.push_back(synthetic_scan(i));
  }
  if (scans.empty()) {
    std::fprintf(stderr, "places_bench: no .pcd scans in %s\n", dir.c_str());
    return 2;
  }
  std::size_t points = 0;
  for (const auto& s : scans) points += s.size();

  std::vector<Eigen::VectorXd> descriptors;
  std::vector<double> dominant_rad;
  semmap::places::ndt_histogram(scans.front());  // warm-up (page faults, allocator)
  const auto t0 = Clock::now();
  for (const auto& s : scans) {
    const semmap::places::NdtHistogram h = semmap::places::ndt_histogram(s);
    descriptors.push_back(h.bins);
    dominant_rad.push_back(h.dominant_azimuth_rad);
  }
  const double descriptor_ms = ms_since(t0) / static_cast<double>(scans.size());
  std::printf("descriptor: %zu scans, %.0f points per scan, %.2f ms per scan, %d bins (%.0f x smaller than xyz floats)\n",
              scans.size(), double(points) / double(scans.size()), descriptor_ms, int(descriptors.front().size()),
              3.0 * double(points) / double(scans.size()) / double(descriptors.front().size()));

  std::filesystem::path scans_path(dir);
  if (scans_path.filename().empty()) scans_path = scans_path.parent_path();  // "DIR/"
  const std::string poses_tum = dir.empty() ? "" : (scans_path.parent_path() / "poses.tum").string();
  if (!poses_tum.empty() && std::filesystem::exists(poses_tum)) {
    const semmap::Trajectory poses = semmap::read_tum(poses_tum);
    int pairs = 0, flips = 0;
    double flip_distance = 0.0, other_distance = 0.0;
    for (std::size_t i = 0; i + 1 < files.size(); ++i) {
      const std::uint64_t a = std::stoull(std::filesystem::path(files[i]).stem().string());
      const std::uint64_t b = std::stoull(std::filesystem::path(files[i + 1]).stem().string());
      if (a >= poses.size() || b >= poses.size()) continue;
      const auto yaw = [&](std::uint64_t k) {
        const Eigen::Matrix3d r = poses[k].T_frame_body.rotation();
        return std::atan2(r(1, 0), r(0, 0));
      };
      // Map-frame wall direction = sensor-frame direction + the robot's yaw, modulo 180 degrees.
      const double change = std::remainder(dominant_rad[i + 1] + yaw(b) - dominant_rad[i] - yaw(a), M_PI);
      const double distance = (descriptors[i + 1] - descriptors[i]).norm();
      ++pairs;
      if (std::abs(change) > M_PI / 4) {
        ++flips;
        flip_distance += distance;
      } else {
        other_distance += distance;
      }
    }
    std::printf("dominant direction: %d of %d consecutive pairs flip (> 45 deg in the map frame); mean distance %.3f "
                "flipped, %.3f not\n",
                flips, pairs, flips > 0 ? flip_distance / flips : 0.0,
                pairs > flips ? other_distance / (pairs - flips) : 0.0);
  }

  std::mt19937 rng(7);
  std::normal_distribution<double> jitter(0.0, 0.005);
  std::vector<Eigen::VectorXd> many;
  for (int i = 0; i < 5000; ++i) {
    Eigen::VectorXd d = descriptors[static_cast<std::size_t>(i) % descriptors.size()];
    for (Eigen::Index k = 0; k < d.size(); ++k) d(k) = std::max(0.0, d(k) + (d(k) > 0 ? jitter(rng) : 0.0));
    many.push_back(d);
  }
  for (double dl : {delta, delta / 2}) {
    const auto t1 = Clock::now();
    const auto categories = semmap::places::categorise_places(many, dl);
    std::printf("clustering: 5000 descriptors at delta %.3g: %d categories, %.1f ms\n", dl, categories.category_count(),
                ms_since(t1));
  }
  const auto t2 = Clock::now();
  const auto full = semmap::places::categorise_places(many, 1e-9);
  std::printf("clustering: 5000 descriptors, the whole tree (delta 1e-9): %d categories, %.1f ms\n", full.category_count(),
              ms_since(t2));
  return 0;
}
