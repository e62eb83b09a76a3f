#pragma once
// Writes received clouds of one robot and topic: NNNNNN.pcd per cloud and an index.csv with
// seq, stamp_ns, points and the CRC-32 of the packed xyz floats (so a test, or a user, can check
// that every cloud arrived complete, unaltered and in order without reading the PCDs).

#include <cstdint>
#include <fstream>
#include <string>

#include "semmap/core/point_cloud.hpp"

namespace semmap::recorder {

class CloudLog {
 public:
  // Creates the directory; throws std::runtime_error naming it when that fails.
  CloudLog(const std::string& directory, bool write_clouds);
  void add(const PointCloud& cloud);
  void flush();
  std::uint64_t count() const { return count_; }

 private:
  std::string directory_;
  bool write_clouds_;
  std::ofstream index_;
  std::uint64_t count_ = 0;
};

// The CRC-32 of a cloud's packed xyz floats, as index.csv stores it.
std::uint32_t xyz_crc32(const PointCloud& cloud);

}  // namespace semmap::recorder
