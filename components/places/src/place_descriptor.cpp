#include "semmap/places/place_descriptor.hpp"

#include <stdexcept>

namespace semmap::places {

std::string descriptor_kind_name(PlaceDescriptorKind kind) {
  return kind == PlaceDescriptorKind::kNdtHistogram ? "ndt_histogram" : "ndt_histogram+openness";
}

std::optional<PlaceDescriptorKind> parse_descriptor_kind(const std::string& name) {
  if (name == "ndt_histogram") return PlaceDescriptorKind::kNdtHistogram;
  if (name == "ndt_histogram+openness") return PlaceDescriptorKind::kNdtHistogramOpenness;
  return std::nullopt;
}

double default_delta(PlaceDescriptorKind kind) { return kind == PlaceDescriptorKind::kNdtHistogram ? 0.1 : 0.2; }

std::optional<OptionError> PlaceDescriptorOptions::Validate() const {
  if (auto e = ndt.Validate()) return e;
  if (kind == PlaceDescriptorKind::kNdtHistogram) return std::nullopt;
  if (auto e = openness.Validate()) return e;
  if (!(openness_weight > 0.0 && openness_weight < 1.0)) {
    return OptionError{"openness_weight", "must be in (0, 1) (got " + std::to_string(openness_weight) +
                                              "); descriptor ndt_histogram leaves openness out"};
  }
  return std::nullopt;
}

int PlaceDescriptorOptions::size() const {
  return ndt.size() + (kind == PlaceDescriptorKind::kNdtHistogramOpenness ? openness.size() : 0);
}

PlaceDescriptor place_descriptor(const PointCloud& scan_sensor, const PlaceDescriptorOptions& options) {
  if (auto e = options.Validate()) throw std::invalid_argument("PlaceDescriptorOptions." + e->field + ": " + e->rule);
  PlaceDescriptor out;
  out.ndt = ndt_histogram(scan_sensor, options.ndt);
  if (options.kind == PlaceDescriptorKind::kNdtHistogram) {
    out.values = out.ndt.bins;
    return out;
  }
  out.values = combined_descriptor(out.ndt.bins, openness_histogram(scan_sensor, options.openness), options.openness_weight);
  return out;
}

Eigen::VectorXd combined_descriptor(const Eigen::VectorXd& ndt_bins, const Eigen::VectorXd& openness,
                                    double openness_weight) {
  Eigen::VectorXd out(ndt_bins.size() + openness.size());
  out << (1.0 - openness_weight) * ndt_bins, openness_weight * openness;
  return out;
}

}  // namespace semmap::places
