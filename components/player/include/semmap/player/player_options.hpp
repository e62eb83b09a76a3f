#pragma once
// What the player plays and how.

#include <optional>
#include <string>

#include "semmap/core/config.hpp"
#include "semmap/core/options.hpp"
#include "semmap/core/synthetic_scans.hpp"

namespace semmap::player {

enum class ScanSourceKind {
  kPcdDirectory,    // every *.pcd in `path`, in file-name order
  kKittiDirectory,  // every *.bin in `path` (KITTI Velodyne), in file-name order
  kSynthetic,       // the built-in synthetic room (semmap/core/synthetic_scans.hpp)
};

enum class BadScanPolicy { kSkip, kStop };

struct PlayerOptions {
  ScanSourceKind source = ScanSourceKind::kSynthetic;
  std::string path;              // the scan directory (pcd_directory, kitti_directory)
  std::string ground_truth_tum;  // optional TUM file with one pose per scan (T_map_sensor)
  double rate_hz = 10.0;         // scans per second
  int loops = 1;                 // passes over the sequence; 0 plays until stopped
  BadScanPolicy on_bad_scan = BadScanPolicy::kSkip;  // a scan that fails to load: skip it or stop
  std::string qos = "stream";    // stream (newest wins) or lossless (every scan arrives)
  int wait_for_readers = 0;      // start playing once this many readers are matched
  double wait_timeout_s = 30.0;  // s; give up waiting for readers (and fail) after this
  std::string frame_id = "sensor";
  SyntheticScanOptions synthetic;  // for source: synthetic

  std::optional<OptionError> Validate() const;
};

// Reads the player's params (strictly: unknown keys are left for check_all_keys_used to report).
// Relative paths resolve against the config file's directory.
PlayerOptions read_player_options(const config::Node& params);

}  // namespace semmap::player
