#pragma once
// A finite, indexable sequence of scans: a directory of files, or the synthetic room.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "semmap/core/point_cloud.hpp"
#include "semmap/core/pose.hpp"
#include "semmap/player/player_options.hpp"

namespace semmap::player {

class ScanSource {
 public:
  virtual ~ScanSource() = default;
  virtual std::size_t size() const = 0;
  // Loads scan i (in the sensor frame). Throws ParseError naming the file when it is malformed.
  virtual PointCloud load(std::size_t index) const = 0;
  // Where scan i comes from, for messages ("scans/000012.pcd", "synthetic #12").
  virtual std::string name(std::size_t index) const = 0;
  // Ground truth T_map_sensor, one pose per scan, when the source has it.
  virtual std::optional<Trajectory> ground_truth() const { return std::nullopt; }
};

// Throws std::runtime_error when the directory holds no scans of the expected kind, and
// ParseError when the ground-truth file is malformed or its pose count differs from the scans'.
std::unique_ptr<ScanSource> open_scan_source(const PlayerOptions& options);

}  // namespace semmap::player
