// Point-cloud file loading: semmap's PCD and PLY readers beside PCL's (pcl::io::loadPCDFile,
// pcl::io::loadPLYFile) on the same ~100 MB files, each load in a fresh child process so that the
// peak resident memory of each is its own.
//
//   io_bench [--points N] [--dir DIR]     (default 6,553,600 points x y z intensity = 104.9 MB)
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>
#include <pcl/point_types.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <string>

#include "semmap/core/pcd.hpp"
#include "semmap/core/ply.hpp"

namespace {

using Clock = std::chrono::steady_clock;

struct Sample {
  double seconds = 0;
  double peak_rss_mib = 0;
  std::size_t points = 0;
};

// Runs `load` in a child; the child reports its time, peak RSS and point count through a pipe.
Sample measure(const std::function<std::size_t()>& load) {
  int fds[2];
  if (pipe(fds) != 0) return {};
  const pid_t pid = fork();
  if (pid == 0) {
    close(fds[0]);
    const auto t0 = Clock::now();
    const std::size_t points = load();
    Sample s;
    s.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    s.peak_rss_mib = static_cast<double>(usage.ru_maxrss) / 1024.0;
    s.points = points;
    const ssize_t written = write(fds[1], &s, sizeof(s));
    _exit(written == sizeof(s) ? 0 : 1);
  }
  close(fds[1]);
  Sample s;
  const ssize_t got = read(fds[0], &s, sizeof(s));
  close(fds[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  return got == sizeof(s) ? s : Sample{};
}

Sample best_of(int runs, const std::function<std::size_t()>& load) {
  Sample best;
  for (int i = 0; i < runs; ++i) {
    const Sample s = measure(load);
    if (i == 0 || s.seconds < best.seconds) best = s;
  }
  return best;
}

void row(const char* what, const char* who, const Sample& s, double mb) {
  std::printf("| %s | %s | %.3f | %.0f | %.0f | %zu |\n", what, who, s.seconds, mb / s.seconds, s.peak_rss_mib, s.points);
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  std::size_t n = 6'553'600;
  std::string dir = std::filesystem::temp_directory_path().string();
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string key = argv[i];
    if (key == "--points") n = std::stoull(argv[i + 1]);
    else if (key == "--dir") dir = argv[i + 1];
    else {
      std::fprintf(stderr, "usage: io_bench [--points N] [--dir DIR]\n");
      return 2;
    }
  }
  semmap::PointCloud cloud;
  cloud.points.resize(n);
  cloud.intensity.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    cloud.points[i] = Eigen::Vector3f(static_cast<float>(i % 1000) * 0.01f, static_cast<float>(i / 1000) * 0.01f, 1.5f);
    cloud.intensity[i] = static_cast<float>(i % 256);
  }
  const std::string pcd = dir + "/semmap_io_bench.pcd", ply = dir + "/semmap_io_bench.ply";
  semmap::write_pcd(pcd, cloud);
  semmap::write_ply(ply, cloud);
  cloud = {};
  const double pcd_mb = static_cast<double>(std::filesystem::file_size(pcd)) / 1e6;
  const double ply_mb = static_cast<double>(std::filesystem::file_size(ply)) / 1e6;
  std::printf("%zu points (x y z intensity, float32): PCD binary %.1f MB, PLY binary_little_endian %.1f MB; "
              "best of 3 loads each, files in the page cache\n\n", n, pcd_mb, ply_mb);
  std::printf("| file | reader | seconds | MB/s | peak RSS MiB | points |\n|---|---|---|---|---|---|\n");

  row("PCD", "semmap read_pcd", best_of(3, [&] { return semmap::read_pcd(pcd).size(); }), pcd_mb);
  row("PCD", "PCL loadPCDFile<PointXYZI>", best_of(3, [&] {
        pcl::PointCloud<pcl::PointXYZI> c;
        pcl::io::loadPCDFile(pcd, c);
        return c.size();
      }), pcd_mb);
  row("PLY", "semmap read_ply", best_of(3, [&] { return semmap::read_ply(ply).size(); }), ply_mb);
  row("PLY", "PCL loadPLYFile<PointXYZI>", best_of(3, [&] {
        pcl::PointCloud<pcl::PointXYZI> c;
        pcl::io::loadPLYFile(ply, c);
        return c.size();
      }), ply_mb);
  std::filesystem::remove(pcd);
  std::filesystem::remove(ply);
  return 0;
}
