// semmap eval-shelves: detected pick-slots against ground truth (both pick-slot JSON, e.g. the
// simulator's ground_truth/pick_slots.json): precision, recall and F1 of a one-to-one matching
// of slot centres (docs/methods/shelves.md, "Evaluation").
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>

#include <nlohmann/json.hpp>

#include "semmap/core/pick_slots.hpp"
#include "semmap/core/tum.hpp"
#include "semmap/mapping/trajectory_metrics.hpp"
#include "semmap/shelves/slot_evaluation.hpp"
#include "tool.hpp"

namespace semmap::tools {
namespace {

struct EvalShelvesArgs {
  std::string detected_path, truth_path, trajectory_tum, align_to_tum;
  bool json = false;
  shelves::SlotEvaluationOptions options;
};

constexpr std::size_t kListedUnmatched = 10;  // per kind, so a bad run stays readable

void print_unmatched(const char* what, const std::vector<std::size_t>& indices, const std::vector<PickSlot>& slots) {
  for (std::size_t k = 0; k < std::min(indices.size(), kListedUnmatched); ++k) {
    const PickSlot& s = slots[indices[k]];
    std::printf("  %s %s at (%.3f, %.3f) m\n", what, s.id.c_str(), s.center_m.x(), s.center_m.y());
  }
  if (indices.size() > kListedUnmatched) std::printf("  ... and %zu more\n", indices.size() - kListedUnmatched);
}

int run_eval_shelves(const EvalShelvesArgs& args) {
  if (auto e = args.options.Validate()) {
    std::cerr << "semmap eval-shelves: --max-distance: " << e->rule << "\n";
    return 2;
  }
  if (args.trajectory_tum.empty() != args.align_to_tum.empty()) {
    std::cerr << "semmap eval-shelves: --trajectory and --align-to go together\n";
    return 2;
  }
  std::vector<PickSlot> detected = read_pick_slots(args.detected_path);
  if (!args.align_to_tum.empty()) {
    // The detection's map frame (semmap map's: the first keyframe's sensor) put in the truth's,
    // by a turn about z and a shift fitting the trajectory to the reference trajectory.
    const Eigen::Isometry3d T_truth_map =
        mapping::planar_alignment(read_tum(args.trajectory_tum), read_tum(args.align_to_tum));
    const double yaw = std::atan2(T_truth_map.linear()(1, 0), T_truth_map.linear()(0, 0));
    for (PickSlot& slot : detected) {
      slot.center_m = T_truth_map * slot.center_m;
      slot.yaw_rad += yaw;
    }
  }
  const std::vector<PickSlot> truth = read_pick_slots(args.truth_path);
  const shelves::SlotEvaluation r = shelves::evaluate_slots(detected, truth, args.options);

  if (args.json) {
    nlohmann::ordered_json j;
    j["precision"] = r.precision;
    j["recall"] = r.recall;
    j["f1"] = r.f1;
    j["true_positives"] = r.true_positives;
    j["false_positives"] = r.false_positives;
    j["false_negatives"] = r.false_negatives;
    j["ignored"] = r.ignored_detections;
    j["max_distance_m"] = args.options.max_distance_m;
    j["unmatched_detected"] = nlohmann::ordered_json::array();
    for (std::size_t i : r.unmatched_detected) j["unmatched_detected"].push_back(detected[i].id);
    j["unmatched_truth"] = nlohmann::ordered_json::array();
    for (std::size_t i : r.unmatched_truth) j["unmatched_truth"].push_back(truth[i].id);
    std::cout << j.dump() << "\n";
    return 0;
  }
  std::printf("precision %.3f, recall %.3f, F1 %.3f (TP %zu, FP %zu, FN %zu, ignored %zu; match within %g m)\n",
              r.precision, r.recall, r.f1, r.true_positives, r.false_positives, r.false_negatives,
              r.ignored_detections, args.options.max_distance_m);
  print_unmatched("false positive (detected, no truth slot near):", r.unmatched_detected, detected);
  print_unmatched("false negative (truth, not detected):", r.unmatched_truth, truth);
  return 0;
}

}  // namespace

Tool add_eval_shelves(CLI::App& app) {
  auto* command = app.add_subcommand("eval-shelves", "precision, recall and F1 of detected pick-slots against ground truth");
  auto args = std::make_shared<EvalShelvesArgs>();
  command->add_option("--detected", args->detected_path, "detected pick-slots (pick-slot JSON, docs/formats.md)")->required();
  command->add_option("--truth", args->truth_path, "true pick-slots, e.g. the simulator's ground_truth/pick_slots.json")
      ->required();
  command->add_option("--trajectory", args->trajectory_tum, "the detection map's trajectory (TUM), e.g. semmap map's trajectory.tum");
  command->add_option("--align-to", args->align_to_tum,
                      "with --trajectory: the truth's trajectory (TUM); the detections are put in its frame first");
  command->add_flag("--json", args->json, "one JSON object on stdout instead of the human summary");
  command->add_option("--max-distance", args->options.max_distance_m, "largest x-y distance of matched centres, m")
      ->capture_default_str();
  command->add_flag("--all-slots", args->options.count_not_in_production,
                    "count truth slots not in production too (default: they are don't care)");
  return {command, [args] { return run_eval_shelves(*args); }};
}

}  // namespace semmap::tools
