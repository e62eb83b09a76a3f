#pragma once
// The descriptor places are clustered by: the seed's NDT histogram alone, or the NDT histogram
// followed by the openness signature (docs/methods/places.md, "Descriptor"). Both parts sum to one
// on their own; the combined vector holds (1 - w) times the histogram and w times the openness, so
// the Euclidean distance k-means uses weighs them by w.

#include <optional>
#include <string>

#include <Eigen/Core>

#include "semmap/core/options.hpp"
#include "semmap/core/point_cloud.hpp"
#include "semmap/places/ndt_histogram.hpp"
#include "semmap/places/openness.hpp"

namespace semmap::places {

enum class PlaceDescriptorKind {
  kNdtHistogram,          // the seed's descriptor (section 6)
  kNdtHistogramOpenness,  // the NDT histogram and the openness signature
};

// "ndt_histogram" / "ndt_histogram+openness": the config and CLI spelling.
std::string descriptor_kind_name(PlaceDescriptorKind kind);
std::optional<PlaceDescriptorKind> parse_descriptor_kind(const std::string& name);

// The places component's default delta when its config gives none: 0.1 for the NDT histogram
// (2-7 categories on the shipped simulated warehouses), 0.2 with openness, whose shares move more
// between places (2-3 categories there; docs/methods/places.md).
double default_delta(PlaceDescriptorKind kind);

struct PlaceDescriptorOptions {
  PlaceDescriptorKind kind = PlaceDescriptorKind::kNdtHistogramOpenness;
  NdtHistogramOptions ndt;
  OpennessOptions openness;
  double openness_weight = 0.5;  // w in (0, 1): the openness part's share (kNdtHistogramOpenness only)

  std::optional<OptionError> Validate() const;
  int size() const;
};

struct PlaceDescriptor {
  Eigen::VectorXd values;  // what categorise_places clusters
  NdtHistogram ndt;        // the histogram part, with its cell counts and dominant direction
};

// [(1 - w) * ndt_bins, w * openness]: the combined descriptor from its two parts.
Eigen::VectorXd combined_descriptor(const Eigen::VectorXd& ndt_bins, const Eigen::VectorXd& openness,
                                    double openness_weight);

// Throws std::invalid_argument when options.Validate() fails.
PlaceDescriptor place_descriptor(const PointCloud& scan_sensor, const PlaceDescriptorOptions& options = {});

}  // namespace semmap::places
