#include "semmap/player/player_options.hpp"

#include <filesystem>

namespace semmap::player {

std::optional<OptionError> PlayerOptions::Validate() const {
  // 1 mHz to 10 kHz: 1e-300 made the period overflow to a negative wait (446,672 scans in 8 s).
  if (auto e = require_in_range("rate_hz", rate_hz, 1e-3, 1e4)) return e;
  if (auto e = require_in_range("synthetic.scan_rate_hz", synthetic.scan_rate_hz, 1e-3, 1e4)) return e;
  if (auto e = require_non_negative("loops", loops)) return e;
  if (auto e = require_non_negative("wait_for_readers", wait_for_readers)) return e;
  if (auto e = require_positive("wait_timeout_s", wait_timeout_s)) return e;
  if (qos != "stream" && qos != "lossless") return OptionError{"qos", "must be stream or lossless (got " + qos + ")"};
  if (source != ScanSourceKind::kSynthetic) {
    if (path.empty()) return OptionError{"path", "required for this source (a directory of scans)"};
    if (!std::filesystem::is_directory(path)) return OptionError{"path", "not a directory: " + path};
  } else if (!path.empty()) {
    return OptionError{"path", "the synthetic source takes no path"};
  }
  if (!ground_truth_tum.empty() && !std::filesystem::is_regular_file(ground_truth_tum)) {
    return OptionError{"ground_truth_tum", "no such file: " + ground_truth_tum};
  }
  if (source == ScanSourceKind::kSynthetic) {
    if (auto e = synthetic.Validate()) return OptionError{"synthetic." + e->field, e->rule};
  }
  return std::nullopt;
}

PlayerOptions read_player_options(const config::Node& params) {
  PlayerOptions o;
  const std::string source = params.optional<std::string>("source", "synthetic");
  if (source == "pcd_directory") {
    o.source = ScanSourceKind::kPcdDirectory;
  } else if (source == "kitti_directory") {
    o.source = ScanSourceKind::kKittiDirectory;
  } else if (source == "synthetic") {
    o.source = ScanSourceKind::kSynthetic;
  } else {
    params.fail("source", "must be pcd_directory, kitti_directory or synthetic (got " + source + ")");
  }
  if (params.has("path")) o.path = params.resolve_path(params.required<std::string>("path"));
  if (params.has("ground_truth_tum")) {
    o.ground_truth_tum = params.resolve_path(params.required<std::string>("ground_truth_tum"));
  }
  o.rate_hz = params.optional("rate_hz", o.rate_hz);
  o.loops = params.optional("loops", o.loops);
  const std::string policy = params.optional<std::string>("on_bad_scan", "skip");
  if (policy == "skip") {
    o.on_bad_scan = BadScanPolicy::kSkip;
  } else if (policy == "stop") {
    o.on_bad_scan = BadScanPolicy::kStop;
  } else {
    params.fail("on_bad_scan", "must be skip or stop (got " + policy + ")");
  }
  o.qos = params.optional("qos", o.qos);
  o.wait_for_readers = params.optional("wait_for_readers", o.wait_for_readers);
  o.wait_timeout_s = params.optional("wait_timeout_s", o.wait_timeout_s);
  o.frame_id = params.optional("frame_id", o.frame_id);
  if (auto s = params.optional_child("synthetic")) {
    SyntheticScanOptions& y = o.synthetic;
    y.scan_count = s->optional("scan_count", y.scan_count);
    y.room_length_m = s->optional("room_length_m", y.room_length_m);
    y.room_width_m = s->optional("room_width_m", y.room_width_m);
    y.wall_height_m = s->optional("wall_height_m", y.wall_height_m);
    y.pillar_spacing_m = s->optional("pillar_spacing_m", y.pillar_spacing_m);
    y.pillar_width_m = s->optional("pillar_width_m", y.pillar_width_m);
    y.sensor_height_m = s->optional("sensor_height_m", y.sensor_height_m);
    y.speed_mps = s->optional("speed_mps", y.speed_mps);
    y.scan_rate_hz = s->optional("scan_rate_hz", y.scan_rate_hz);
    y.rings = s->optional("rings", y.rings);
    y.vertical_fov_deg = s->optional("vertical_fov_deg", y.vertical_fov_deg);
    y.points_per_ring = s->optional("points_per_ring", y.points_per_ring);
    y.max_range_m = s->optional("max_range_m", y.max_range_m);
  }
  params.check(o.Validate());
  return o;
}

}  // namespace semmap::player
