#pragma once
// A CLiFF-map (Kucner et al.): per location a semi-wrapped Gaussian mixture over (heading, speed),
// the location's intensity p and motion ratio q; and its CSV form, the one ORU's CLiFF-LHMP reads
// (docs/formats.md): one row per mixture component,
//   x,y,theta,rho,cov1,cov2,cov3,cov4,w,motion_ratio,observation_ratio
// (m, m, rad in [0, 2 pi), m/s, the 2x2 covariance of (theta, rho) row-major, the component's
// weight, q, p).

#include <Eigen/Core>
#include <string>
#include <vector>

#include "semmap/core/resource_limits.hpp"

namespace semmap::flow {

struct CliffComponent {
  double weight = 0.0;         // mixing factor; a location's weights sum to 1 when it was fitted here
  double heading_rad = 0.0;    // mean direction of motion, counter-clockwise from +x, in [0, 2 pi)
  double speed_mps = 0.0;      // mean speed
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Identity();  // of (heading rad, speed m/s)
};

struct CliffLocation {
  Eigen::Vector2d position_m = Eigen::Vector2d::Zero();
  // Intensity: observations within the radius, relative to the location that has the most (the
  // reference CSV's observation_ratio: multiples of 1/max, the busiest location at 1).
  double p = 0.0;
  // Motion ratio: the share of those observations that were moving.
  double q = 0.0;
  std::size_t observations = 0;  // within the radius (0 when read from a file)
  std::vector<CliffComponent> components;  // strongest first

  // The component with the largest weight, or nullptr when there is none.
  const CliffComponent* strongest() const;
};

struct CliffMap {
  double grid_m = 0.0;    // lattice step; 0 when unknown
  double radius_m = 0.0;  // 0 when unknown (the CSV does not hold it)
  std::vector<CliffLocation> locations;

  std::size_t component_count() const;
};

// Strict reader: exactly 11 comma-separated finite numbers per line, weights in [0, 1], p and q in
// [0, 1], a symmetric covariance with a positive diagonal; an optional header line naming exactly
// those columns; blank lines skipped. Rows with the same (x, y) form one location (they must agree
// on p and q). grid_m is inferred as the smallest spacing between distinct x or y. Throws
// ParseError naming file and line.
// Also refuses a file that is not regular or is larger than limits.max_file_bytes.
CliffMap read_cliff_csv(const std::string& path, const ResourceLimits& limits = default_resource_limits());
CliffMap parse_cliff_csv(const std::string& text, const std::string& name_for_errors);

// Writes the reference's column format, with the header line when with_header (CLiFF-LHMP's
// pandas reader takes the file as header-less, so off by default). Locations without components
// have no row. Numbers in their shortest exact form. Throws std::runtime_error when the file cannot
// be written.
void write_cliff_csv(const std::string& path, const CliffMap& map, bool with_header = false);
std::string format_cliff_csv(const CliffMap& map, bool with_header = false);

inline constexpr const char* kCliffCsvHeader = "x,y,theta,rho,cov1,cov2,cov3,cov4,w,motion_ratio,observation_ratio";

}  // namespace semmap::flow
