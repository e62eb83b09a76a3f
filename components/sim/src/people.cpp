#include "semmap/sim/people.hpp"

#include <cmath>

namespace semmap::sim {
namespace {

double path_length(const std::vector<Eigen::Vector2d>& path) {
  double length = 0;
  for (std::size_t i = 1; i < path.size(); ++i) length += (path[i] - path[i - 1]).norm();
  return length;
}

// Position and unit direction at arc length s along the path (0 <= s <= length).
std::pair<Eigen::Vector2d, Eigen::Vector2d> along(const std::vector<Eigen::Vector2d>& path, double s) {
  for (std::size_t i = 1; i < path.size(); ++i) {
    const Eigen::Vector2d d = path[i] - path[i - 1];
    const double n = d.norm();
    if (s <= n || i + 1 == path.size()) return {path[i - 1] + d * std::min(s, n) / std::max(n, 1e-9), d / std::max(n, 1e-9)};
    s -= n;
  }
  return {path.back(), Eigen::Vector2d::UnitX()};
}

}  // namespace

std::optional<OptionError> DetectorOptions::Validate() const {
  if (auto e = require_positive("range_m", range_m)) return e;
  if (auto e = require_in_range("miss_probability", miss_probability, 0.0, 1.0)) return e;
  if (auto e = require_non_negative("position_noise_m", position_noise_m)) return e;
  if (auto e = require_non_negative("false_positives_per_scan", false_positives_per_scan)) return e;
  return std::nullopt;
}

PeopleSimulator::PeopleSimulator(const PeopleOptions& options, std::uint32_t seed) : options_(options) {
  std::mt19937 rng(seed ^ 0x5eed1e5u);
  double total_weight = 0;
  for (const PeopleFlow& flow : options_.flows) {
    flow_lengths_m_.push_back(path_length(flow.path_m));
    total_weight += flow.weight;
  }
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::normal_distribution<double> speed(options_.speed_mps, options_.speed_spread_mps);
  for (int i = 0; i < options_.count; ++i) {
    // Flows by weight: the busy corridor gets most of the walkers.
    double pick = unit(rng) * total_weight;
    std::size_t f = 0;
    while (f + 1 < options_.flows.size() && pick > options_.flows[f].weight) pick -= options_.flows[f++].weight;
    walkers_.push_back({i, &options_.flows[f], unit(rng) * 2 * flow_lengths_m_[f], std::max(0.3, speed(rng))});
  }
}

std::vector<PersonState> PeopleSimulator::at(double t_s) const {
  std::vector<PersonState> people;
  for (const Walker& w : walkers_) {
    const std::size_t f = static_cast<std::size_t>(w.flow - options_.flows.data());
    const double length = flow_lengths_m_[f];
    if (length <= 0) continue;
    // There and back: position on a loop of twice the path's length.
    double s = std::fmod(w.offset_m + w.speed_mps * t_s, 2 * length);
    const bool returning = s > length;
    if (returning) s = 2 * length - s;
    auto [position, direction] = along(w.flow->path_m, s);
    people.push_back({w.id, position, (returning ? -direction : direction) * w.speed_mps});
  }
  return people;
}

std::vector<Box> PeopleSimulator::bodies(const std::vector<PersonState>& people) {
  std::vector<Box> boxes;
  for (const PersonState& p : people) {
    Box b;
    b.center_m = {p.position_m.x(), p.position_m.y(), 0.875};
    b.half_size_m = {0.175, 0.25, 0.875};
    b.yaw_rad = std::atan2(p.velocity_mps.y(), p.velocity_mps.x());
    b.label = SurfaceLabel::kPerson;
    boxes.push_back(b);
  }
  return boxes;
}

std::vector<Detection> detect_people(const std::vector<PersonState>& people, const Raycaster& raycaster,
                                     const Eigen::Vector3d& sensor_m, const DetectorOptions& o, std::mt19937& rng) {
  std::vector<Detection> detections;
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::normal_distribution<double> noise(0.0, o.position_noise_m > 0 ? o.position_noise_m : 1.0);
  for (const PersonState& p : people) {
    const Eigen::Vector3d chest(p.position_m.x(), p.position_m.y(), 1.2);
    const Eigen::Vector3d to = chest - sensor_m;
    const double distance = to.norm();
    if (distance > o.range_m || distance < 0.3) continue;
    const auto blocked = raycaster.cast(sensor_m, to / distance, 0.0, distance - 0.3);
    if (blocked && blocked->label != SurfaceLabel::kFloor) continue;
    if (unit(rng) < o.miss_probability) continue;
    Detection d;
    d.position_m = p.position_m;
    if (o.position_noise_m > 0) d.position_m += Eigen::Vector2d(noise(rng), noise(rng));
    d.person_id = p.id;
    detections.push_back(d);
  }
  // False positives: pole-like clutter that a detector mistakes for legs, at random bearings.
  std::poisson_distribution<int> false_count(o.false_positives_per_scan);
  for (int k = false_count(rng); k > 0; --k) {
    const double bearing = unit(rng) * 2 * M_PI;
    const Eigen::Vector3d dir(std::cos(bearing), std::sin(bearing), 0);
    const Eigen::Vector3d origin(sensor_m.x(), sensor_m.y(), 0.8);
    if (auto hit = raycaster.cast(origin, dir, 0.5, o.range_m)) {
      Detection d;
      d.position_m = (origin + dir * hit->range_m).head<2>();
      d.true_positive = false;
      detections.push_back(d);
    }
  }
  return detections;
}

}  // namespace semmap::sim
