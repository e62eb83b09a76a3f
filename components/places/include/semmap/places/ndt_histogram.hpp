#pragma once
// NDT histogram (Magnusson, Andreasson, Nuechter & Lilienthal, JFR 2009): a global appearance
// descriptor of one 3D scan. The scan is cut into NDT cells; each cell is classified as linear,
// planar or spherical by the eigenvalues of its covariance; planar cells are binned by normal
// direction, spherical cells by how close to planar they are, and every cell also by its range
// band. The counts are normalised to sum to one (docs/methods/places.md).
//
// Rotation about the vertical is removed by construction: the scan's dominant wall direction (the
// mode of the near-vertical planes' normal azimuths, modulo 180 degrees) is found, the scan is
// turned so that it points along x and the NDT grid is built again (so walls cut the cells the same
// way whatever the heading), and normal azimuths are measured from it. Two scans taken at the same
// spot with different headings give nearly the same descriptor, and the plain Euclidean distance
// between descriptors is rotation invariant (up to the dominant direction itself flipping between
// two near-equal wall directions ~90 degrees apart; docs/methods/places.md).

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "semmap/core/options.hpp"
#include "semmap/core/point_cloud.hpp"

namespace semmap::places {

struct NdtHistogramOptions {
  double cell_m = 1.0;                 // m, NDT cell edge (ORU's NDT histogram uses 1 m cells)
  int min_points_per_cell = 6;         // cells with fewer points are not classified (count)
  double linear_ratio = 50.0;          // linear when lambda3 > ratio * lambda2 (ORU: 50)
  double planar_ratio = 50.0;          // planar when lambda2 > ratio * lambda1 (ORU: 50)
  // Azimuth sectors over 180 degrees, per elevation ring; even, so that walls perpendicular to the
  // dominant direction fall in a sector's middle (sector n/2), not on an edge between two sectors.
  int planar_azimuth_bins = 12;
  int planar_elevation_rings = 3;      // rings of normal elevation below the cap
  double cap_elevation_deg = 75.0;     // normals steeper than this (floors, ceilings): one bin
  int spherical_bins = 10;             // bins of log(lambda2 / lambda1) in [0, log(planar_ratio))
  std::vector<double> range_limits_m = {5.0, 10.0};  // m, band edges (ORU: 5 and 10: three bands)
  // A wall direction 90 +- 20 degrees from the most frequent one, holding at least this share of
  // its cells, is a near-tie: the direction with the nearer walls is taken as dominant, so that the
  // choice does not flip with the heading (0: off; 0.3 measured on the simulator, docs/methods/places.md).
  double perpendicular_tie_ratio = 0.3;

  std::optional<OptionError> Validate() const;

  int planar_bins() const { return planar_azimuth_bins * planar_elevation_rings + 1; }
  int bins_per_band() const { return 1 + planar_bins() + spherical_bins; }
  int bands() const { return static_cast<int>(range_limits_m.size()) + 1; }
  int size() const { return bins_per_band() * bands(); }
};

struct NdtHistogram {
  Eigen::VectorXd bins;          // normalised (sum 1), or all zero when the scan has no cell
  int cells = 0;                 // classified NDT cells
  int linear = 0, planar = 0, spherical = 0;
  double dominant_azimuth_rad = 0.0;  // dominant wall-normal azimuth, [0, pi), sensor frame
};

// The descriptor of one scan in its sensor frame (range is measured from scan.sensor_origin).
// NaN/inf points are ignored. Throws std::invalid_argument when options.Validate() fails.
NdtHistogram ndt_histogram(const PointCloud& scan_sensor, const NdtHistogramOptions& options = {});

// Euclidean distance between two descriptors of the same options (rotation invariant because the
// descriptors are, see above). Throws std::invalid_argument when the sizes differ.
double histogram_distance(const Eigen::VectorXd& a, const Eigen::VectorXd& b);

}  // namespace semmap::places
