#include "semmap/fleet_align/session_aligner.hpp"

#include <stdexcept>

namespace semmap::fleet_align {
namespace {

constexpr const char* kFleetReference = "fleet";
constexpr const char* kSession = "session";

}  // namespace

SessionAligner::SessionAligner(const FleetAlignOptions& options) : options_(options) {
  if (auto e = options_.Validate()) throw std::invalid_argument("fleet_align: " + e->field + ": " + e->rule);
}

const places::NdtHistogram& SessionAligner::descriptor(const Keyframe& keyframe) {
  auto it = descriptors_.find(keyframe.id);
  // A republished keyframe keeps its id and may bring another cloud: recomputed then.
  if (it == descriptors_.end() || it->second.points != keyframe.cloud.size()) {
    it = descriptors_.insert_or_assign(keyframe.id, Cached{keyframe.cloud.size(),
                                                           places::ndt_histogram(keyframe.cloud, options_.descriptor)})
             .first;
  }
  return it->second.descriptor;
}

AlignmentOutcome SessionAligner::align(const std::vector<Keyframe>& fleet_keyframes,
                                       const std::vector<Keyframe>& session_keyframes,
                                       const std::optional<Eigen::Isometry3d>& prior_T_fleet_session,
                                       const std::function<bool()>& cancelled) {
  FleetAligner aligner(options_);
  // The aligner wants increasing ids per robot: the position in each list (both are by stamp).
  const auto add = [&](const char* robot, const std::vector<Keyframe>& keyframes) {
    for (std::size_t k = 0; k < keyframes.size(); ++k) {
      AlignmentKeyframe a;
      a.id = k;
      a.stamp_ns = keyframes[k].stamp_ns;
      a.T_map_sensor = keyframes[k].T_odom_sensor;
      a.cloud = keyframes[k].cloud;
      aligner.add_keyframe(robot, std::move(a), descriptor(keyframes[k]));
    }
  };
  add(kFleetReference, fleet_keyframes);
  add(kSession, session_keyframes);
  if (fleet_keyframes.empty() || session_keyframes.empty()) {
    AlignmentOutcome outcome;
    outcome.report.status = AlignmentStatus::kTooFewKeyframes;
    outcome.report.keyframes_a = fleet_keyframes.size();
    outcome.report.keyframes_b = session_keyframes.size();
    outcome.report.reason = fleet_keyframes.empty() ? "too few keyframes: the fleet map has none yet"
                                                    : "too few keyframes: the session has none yet";
    return outcome;
  }
  if (!prior_T_fleet_session) return aligner.align(kFleetReference, kSession, std::nullopt, cancelled);
  AlignmentOutcome near_prior = aligner.align(kFleetReference, kSession, prior_T_fleet_session, cancelled);
  if (near_prior.alignment || near_prior.report.status == AlignmentStatus::kCancelled) return near_prior;
  AlignmentOutcome anywhere = aligner.align(kFleetReference, kSession, std::nullopt, cancelled);
  if (anywhere.alignment || anywhere.report.status == AlignmentStatus::kCancelled) return anywhere;
  near_prior.report.reason = "near where it was last seen: " + near_prior.report.reason +
                             "; anywhere by descriptor: " + anywhere.report.reason;
  return near_prior;
}

}  // namespace semmap::fleet_align
