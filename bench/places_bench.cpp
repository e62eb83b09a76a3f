// Place categorisation timing: NDT-histogram descriptor per scan (simulated VLP-16-like scans of
// the coop_like warehouse when a scans folder is given, else synthetic planes) and hierarchical
// k-means++ over 5,000 descriptors (the given scans' descriptors replicated with small jitter).
// Usage: places_bench [SCANS_DIR] [DELTA]   (docs/performance.md, "Places")
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "semmap/core/pcd.hpp"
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
  if (!dir.empty()) {
    std::vector<std::string> files;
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
  semmap::places::ndt_histogram(scans.front());  // warm-up (page faults, allocator)
  const auto t0 = Clock::now();
  for (const auto& s : scans) descriptors.push_back(semmap::places::ndt_histogram(s).bins);
  const double descriptor_ms = ms_since(t0) / static_cast<double>(scans.size());
  std::printf("descriptor: %zu scans, %.0f points per scan, %.2f ms per scan, %d bins (%.0f x smaller than xyz floats)\n",
              scans.size(), double(points) / double(scans.size()), descriptor_ms, int(descriptors.front().size()),
              3.0 * double(points) / double(scans.size()) / double(descriptors.front().size()));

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
