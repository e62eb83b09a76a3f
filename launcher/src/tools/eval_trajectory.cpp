// semmap eval-trajectory: an estimated trajectory (TUM) against a reference (TUM, or the FLASER
// laser poses of a CARMEN log): ATE after an SE(2) or SE(3) alignment, and RPE over consecutive
// poses and over a path distance (docs/methods/mapping.md, "How trajectories are scored").
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <string>

#include <nlohmann/json.hpp>

#include "semmap/core/carmen.hpp"
#include "semmap/core/io_error.hpp"
#include "semmap/core/tum.hpp"
#include "semmap/mapping/scan_sources.hpp"
#include "semmap/mapping/trajectory_metrics.hpp"
#include "tool.hpp"

namespace semmap::tools {
namespace {

using mapping::PoseMatching;
using mapping::TrajectoryAlignment;

struct EvalTrajectoryArgs {
  std::string estimate_path, reference_path;
  std::string match = "auto", align = "auto";
  double delta_m = mapping::TrajectoryEvaluationOptions{}.rpe_delta_m;
  double tolerance_ms = 1e-6 * static_cast<double>(mapping::TrajectoryEvaluationOptions{}.stamp_tolerance_ns);
  bool json = false;
};

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

// A CARMEN log by its name (.log, .log.gz, .gz), else TUM.
bool is_carmen_path(const std::string& path) {
  return ends_with(path, ".log") || ends_with(path, ".log.gz") || ends_with(path, ".gz");
}

Trajectory read_reference(const std::string& path) {
  if (!is_carmen_path(path)) return read_tum(path);
  const CarmenLog log = read_carmen(path);
  if (log.front_scans.empty()) throw ParseError(path, 0, "no FLASER scans in the log (their laser poses are the reference)");
  return mapping::carmen_laser_poses(log);
}

nlohmann::ordered_json stats_json(const mapping::ErrorStats& s) {
  nlohmann::ordered_json j;
  j["count"] = s.count;
  j["rmse"] = s.rmse;
  j["mean"] = s.mean;
  j["median"] = s.median;
  j["max"] = s.max;
  return j;
}

nlohmann::ordered_json rpe_json(const mapping::RelativeError& e) {
  nlohmann::ordered_json j;
  j["pairs"] = e.translation_m.count;
  j["translation_m"] = stats_json(e.translation_m);
  j["rotation_deg"] = stats_json(e.rotation_deg);
  return j;
}

void print_stats(const char* what, const mapping::ErrorStats& s) {
  std::printf("%s rmse %.4f, mean %.4f, median %.4f, max %.4f", what, s.rmse, s.mean, s.median, s.max);
}

void print_rpe(const std::string& what, const mapping::RelativeError& e) {
  std::printf("RPE %s (%zu pairs):", what.c_str(), e.translation_m.count);
  if (e.translation_m.count == 0) {
    std::printf(" none (the reference path is shorter)\n");
    return;
  }
  print_stats(" translation m", e.translation_m);
  print_stats("; rotation deg", e.rotation_deg);
  std::printf("\n");
}

int run_eval_trajectory(const EvalTrajectoryArgs& args) {
  const char* const me = "semmap eval-trajectory: ";
  mapping::TrajectoryEvaluationOptions options;
  static const std::map<std::string, PoseMatching> matchings = {
      {"auto", PoseMatching::kAuto}, {"stamp", PoseMatching::kStamp}, {"order", PoseMatching::kOrder}};
  static const std::map<std::string, TrajectoryAlignment> alignments = {
      {"auto", TrajectoryAlignment::kAuto}, {"se2", TrajectoryAlignment::kSE2}, {"se3", TrajectoryAlignment::kSE3}};
  options.matching = matchings.at(args.match);
  options.alignment = alignments.at(args.align);
  options.rpe_delta_m = args.delta_m;
  if (!(std::isfinite(args.tolerance_ms) && args.tolerance_ms >= 0.0 && args.tolerance_ms <= 1e9)) {
    std::cerr << me << "--tolerance-ms: must be in [0, 1e9] (got " << args.tolerance_ms << ")\n";
    return 2;
  }
  options.stamp_tolerance_ns = std::llround(args.tolerance_ms * 1e6);
  if (auto e = options.Validate()) {
    std::cerr << me << (e->field == "rpe_delta_m" ? "--delta-m" : "--tolerance-ms") << ": " << e->rule << "\n";
    return 2;
  }

  Trajectory estimate, reference;
  try {
    estimate = read_tum(args.estimate_path);
    reference = read_reference(args.reference_path);
  } catch (const ParseError& e) {
    std::cerr << me << e.what() << "\n";
    return 2;
  }
  mapping::TrajectoryEvaluation r;
  try {
    r = mapping::evaluate_trajectory(estimate, reference, options);
  } catch (const std::invalid_argument& e) {
    std::cerr << me << args.estimate_path << " against " << args.reference_path << ": " << e.what() << "\n";
    return 2;
  }
  const bool se2 = r.alignment == TrajectoryAlignment::kSE2;
  const bool by_order = r.match.used == PoseMatching::kOrder;

  if (args.json) {
    nlohmann::ordered_json j;
    j["estimate"] = {{"path", args.estimate_path}, {"poses", r.estimate_poses}, {"planar", mapping::is_planar(estimate)}};
    j["reference"] = {{"path", args.reference_path},
                      {"format", is_carmen_path(args.reference_path) ? "carmen" : "tum"},
                      {"poses", r.reference_poses},
                      {"planar", mapping::is_planar(reference)}};
    j["matching"] = {{"mode", by_order ? "order" : "stamp"},
                     {"pairs", r.match.pairs.size()},
                     {"stamp_tolerance_s", 1e-9 * static_cast<double>(options.stamp_tolerance_ns)},
                     {"reason", r.match.reason}};
    nlohmann::ordered_json T = nlohmann::ordered_json::array();
    for (int row = 0; row < 4; ++row)
      for (int col = 0; col < 4; ++col) T.push_back(r.ate.T_reference_estimate.matrix()(row, col));
    j["alignment"] = {{"mode", se2 ? "se2" : "se3"}, {"reason", r.alignment_reason}, {"T_reference_estimate", T}};
    j["ate_m"] = stats_json(r.ate.translation_m);
    j["rpe_consecutive"] = rpe_json(r.rpe_consecutive);
    j["rpe_delta"] = rpe_json(r.rpe_delta);
    j["rpe_delta"]["delta_m"] = options.rpe_delta_m;
    std::cout << j.dump() << "\n";
    return 0;
  }
  std::printf("estimate %s: %zu poses; reference %s: %zu poses%s\n", args.estimate_path.c_str(), r.estimate_poses,
              args.reference_path.c_str(), r.reference_poses,
              is_carmen_path(args.reference_path) ? " (the log's FLASER laser poses)" : "");
  std::printf("matched %s\n", r.match.reason.c_str());
  std::printf("aligned by %s: %s\n", se2 ? "SE(2) (yaw + translation)" : "SE(3) (rotation + translation)",
              r.alignment_reason.c_str());
  print_stats("ATE m:", r.ate.translation_m);
  std::printf(" (%zu poses)\n", r.ate.translation_m.count);
  print_rpe("consecutive", r.rpe_consecutive);
  char delta[48];
  std::snprintf(delta, sizeof(delta), "%g m", options.rpe_delta_m);
  print_rpe(delta, r.rpe_delta);
  return 0;
}

}  // namespace

Tool add_eval_trajectory(CLI::App& app) {
  auto* command = app.add_subcommand(
      "eval-trajectory", "ATE and RPE of an estimated trajectory (TUM) against a reference (TUM or a CARMEN log)");
  auto args = std::make_shared<EvalTrajectoryArgs>();
  command->add_option("estimate", args->estimate_path, "the estimated trajectory (TUM), e.g. semmap map's trajectory.tum")
      ->required();
  command
      ->add_option("--reference", args->reference_path,
                   "the reference: a TUM file, or a CARMEN log (.log, .log.gz, .gz) whose FLASER laser poses are it")
      ->required();
  command
      ->add_option("--match", args->match,
                   "how poses are paired: stamp (nearest within --tolerance-ms), order (pose i with pose i), or auto "
                   "(order when both have as many poses and the stamps repeat, decrease or are all 0; else stamp)")
      ->check(CLI::IsMember({"auto", "stamp", "order"}))
      ->capture_default_str();
  command
      ->add_option("--align", args->align,
                   "ATE alignment: se2 (yaw + translation), se3 (rotation + translation, no scale), or auto (se2 when "
                   "both trajectories are planar)")
      ->check(CLI::IsMember({"auto", "se2", "se3"}))
      ->capture_default_str();
  command->add_option("--delta-m", args->delta_m, "path distance of the second RPE, m of reference path")
      ->capture_default_str();
  command->add_option("--tolerance-ms", args->tolerance_ms, "matching by stamp: largest stamp difference, ms")
      ->capture_default_str();
  command->add_flag("--json", args->json,
                    "print one JSON object: estimate, reference, matching, alignment, ate_m, rpe_consecutive, "
                    "rpe_delta (docs/formats.md)");
  return {command, [=] { return run_eval_trajectory(*args); }};
}

}  // namespace semmap::tools
