#include "semmap/flow/build_cliff_map.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <unordered_map>

#include "semmap/core/format.hpp"
#include "semmap/flow/semi_wrapped_mixture.hpp"

namespace semmap::flow {
namespace {

// Lattice size beyond which the observations' extent is a unit mistake rather than a site.
constexpr double kMaxLatticeNodes = 2e7;

std::int64_t bucket_key(std::int64_t bx, std::int64_t by) { return bx * 73856093LL ^ by * 19349663LL; }

}  // namespace

CliffBuild build_cliff_map(const std::vector<PersonObservation>& observations, const CliffOptions& options) {
  if (const auto error = options.Validate()) {
    throw std::invalid_argument("CliffOptions." + error->field + " " + error->rule);
  }
  const auto start = std::chrono::steady_clock::now();
  CliffBuild build;
  build.map.grid_m = options.grid_m;
  build.map.radius_m = options.radius_m;
  build.observations_in = observations.size();

  std::vector<const PersonObservation*> used;
  std::size_t not_finite = 0, negative_speed = 0;
  std::unordered_map<std::int64_t, double> last_stamp;
  for (const PersonObservation& o : observations) {
    if (!std::isfinite(o.x_m) || !std::isfinite(o.y_m) || !std::isfinite(o.speed_mps) || !std::isfinite(o.heading_rad) ||
        !std::isfinite(o.stamp_s)) {
      ++not_finite;
      continue;
    }
    if (o.speed_mps < 0.0) {
      ++negative_speed;
      continue;
    }
    const auto [it, first] = last_stamp.emplace(o.person_id, o.stamp_s);
    if (!first) {
      if (o.stamp_s < it->second) ++build.time_reversals;
      it->second = o.stamp_s;
    }
    used.push_back(&o);
    if (o.speed_mps >= options.still_speed_mps) ++build.observations_moving;
  }
  build.observations_used = used.size();
  if (not_finite > 0) build.notes.push_back(std::to_string(not_finite) + " observations with a non-finite value dropped");
  if (negative_speed > 0) build.notes.push_back(std::to_string(negative_speed) + " observations with a negative speed dropped");
  if (build.time_reversals > 0) {
    build.notes.push_back(std::to_string(build.time_reversals) +
                          " steps back in time within a person's track (used anyway: the map does not depend on time)");
  }
  if (used.empty()) {
    build.notes.push_back("no observations: the map is empty");
    return build;
  }

  double min_x = used[0]->x_m, max_x = min_x, min_y = used[0]->y_m, max_y = min_y;
  for (const PersonObservation* o : used) {
    min_x = std::min(min_x, o->x_m);
    max_x = std::max(max_x, o->x_m);
    min_y = std::min(min_y, o->y_m);
    max_y = std::max(max_y, o->y_m);
  }
  const double g = options.grid_m, r = options.radius_m;
  const double kx0 = std::floor((min_x - r - options.grid_origin_x_m) / g), kx1 = std::ceil((max_x + r - options.grid_origin_x_m) / g);
  const double ky0 = std::floor((min_y - r - options.grid_origin_y_m) / g), ky1 = std::ceil((max_y + r - options.grid_origin_y_m) / g);
  const double nodes = (kx1 - kx0 + 1.0) * (ky1 - ky0 + 1.0);
  if (nodes > kMaxLatticeNodes) {
    throw std::invalid_argument("the observations span " + format_number(max_x - min_x) + " x " + format_number(max_y - min_y) +
                                " m: " + format_number(nodes) + " locations at grid_m " + format_number(g) +
                                " (more than " + format_number(kMaxLatticeNodes) + "; are the positions in metres?)");
  }

  // Buckets of radius_m: a location's observations are in its bucket and the 8 around it.
  std::unordered_map<std::int64_t, std::vector<std::uint32_t>> buckets;
  for (std::uint32_t i = 0; i < used.size(); ++i) {
    const auto bx = static_cast<std::int64_t>(std::floor(used[i]->x_m / r));
    const auto by = static_cast<std::int64_t>(std::floor(used[i]->y_m / r));
    buckets[bucket_key(bx, by)].push_back(i);
  }

  std::vector<HeadingSpeed> moving;
  std::vector<std::uint32_t> near;
  std::size_t without_components = 0;
  for (double ky = ky0; ky <= ky1; ++ky) {
    for (double kx = kx0; kx <= kx1; ++kx) {
      ++build.lattice_nodes;
      const Eigen::Vector2d centre(options.grid_origin_x_m + kx * g, options.grid_origin_y_m + ky * g);
      const auto bx = static_cast<std::int64_t>(std::floor(centre.x() / r));
      const auto by = static_cast<std::int64_t>(std::floor(centre.y() / r));
      near.clear();
      for (std::int64_t dy = -1; dy <= 1; ++dy) {
        for (std::int64_t dx = -1; dx <= 1; ++dx) {
          const auto it = buckets.find(bucket_key(bx + dx, by + dy));
          if (it == buckets.end()) continue;
          for (std::uint32_t i : it->second) {
            const double ddx = used[i]->x_m - centre.x(), ddy = used[i]->y_m - centre.y();
            if (ddx * ddx + ddy * ddy <= r * r) near.push_back(i);
          }
        }
      }
      // Distinct buckets can share a hash key: count each observation once.
      std::sort(near.begin(), near.end());
      near.erase(std::unique(near.begin(), near.end()), near.end());
      if (near.size() < static_cast<std::size_t>(options.min_observations)) continue;
      moving.clear();
      for (std::uint32_t i : near) {
        if (used[i]->speed_mps >= options.still_speed_mps) moving.emplace_back(used[i]->heading_rad, used[i]->speed_mps);
      }
      CliffLocation location;
      location.position_m = centre;
      location.observations = near.size();
      location.q = static_cast<double>(moving.size()) / static_cast<double>(near.size());
      if (moving.size() > static_cast<std::size_t>(options.max_fit_observations)) {
        std::vector<HeadingSpeed> subsample;
        const double stride = static_cast<double>(moving.size()) / options.max_fit_observations;
        for (int i = 0; i < options.max_fit_observations; ++i) subsample.push_back(moving[static_cast<std::size_t>(i * stride)]);
        moving.swap(subsample);
      }
      location.components = fit_semi_wrapped_mixture(moving, options).components;
      if (location.components.empty()) ++without_components;
      build.map.locations.push_back(std::move(location));
    }
  }
  std::size_t busiest = 0;
  for (const CliffLocation& l : build.map.locations) busiest = std::max(busiest, l.observations);
  for (CliffLocation& l : build.map.locations) l.p = static_cast<double>(l.observations) / static_cast<double>(busiest);
  if (build.map.locations.empty()) {
    build.notes.push_back("no location has " + std::to_string(options.min_observations) + " observations within " +
                          format_number(r) + " m: the map is empty");
  } else if (without_components > 0) {
    build.notes.push_back(std::to_string(without_components) +
                          " locations without a direction mixture (too few moving observations, or all alike)");
  }
  build.time_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return build;
}

}  // namespace semmap::flow
