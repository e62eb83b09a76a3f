#include "semmap/recorder/cloud_log.hpp"

#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "semmap/core/checksum.hpp"
#include "semmap/core/pcd.hpp"

namespace semmap::recorder {

std::uint32_t xyz_crc32(const PointCloud& cloud) {
  return crc32(cloud.points.data(), cloud.points.size() * sizeof(Eigen::Vector3f));
}

CloudLog::CloudLog(const std::string& directory, bool write_clouds)
    : directory_(directory), write_clouds_(write_clouds) {
  std::error_code ec;
  std::filesystem::create_directories(directory, ec);
  if (ec) throw std::runtime_error(directory + ": cannot create the directory: " + ec.message());
  index_.open(directory + "/index.csv");
  if (!index_) throw std::runtime_error(directory + "/index.csv: cannot open for writing");
  index_ << "seq,stamp_ns,points,crc32_xyz\n";
}

void CloudLog::add(const PointCloud& cloud) {
  if (write_clouds_) {
    char name[32];
    std::snprintf(name, sizeof(name), "/%06llu.pcd", static_cast<unsigned long long>(count_));
    write_pcd(directory_ + name, cloud);
  }
  // Flushed per row, so the index can be followed while the recorder runs.
  index_ << cloud.seq << ',' << cloud.stamp_ns << ',' << cloud.size() << ',' << xyz_crc32(cloud) << '\n' << std::flush;
  if (!index_) throw std::runtime_error(directory_ + "/index.csv: write failed");
  ++count_;
}

void CloudLog::flush() { index_.flush(); }

}  // namespace semmap::recorder
