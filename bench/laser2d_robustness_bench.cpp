// The 2D mapping's robustness suite (issue 19): each shared CARMEN log of ../shared/data/laser2d mapped
// with the 2D defaults (loop closure on) as recorded and as a real log can go wrong:
//   stamps constant     every scan carries the first scan's stamp
//   stamps 0            every stamp 0 (orebro as recorded)
//   stamps jittered     each stamp moved by up to +-0.5 s (uniform, seed 1): some go back in time
//   every second scan   scans 1, 3, 5, ... dropped (the reference too): twice the motion per scan
//   5 % max range       5 % of the beams (uniform, seed 2) set to 50 m, the "no return" cut
// A variant passes when its ATE (SE(2)-aligned, poses matched by scan order) is within 1.5x the
// clean run's. Prints a markdown table per log and a summary.
//   laser2d_robustness_bench [--only NAME] [--out DIR] [--params FILE] [--variant TEXT]
// --params: mapping options over the 2D defaults (semmap map's format); --variant: only the
// variants whose name contains TEXT.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <random>
#include <string>
#include <string_view>
#include <vector>

#include "semmap/core/carmen.hpp"
#include "semmap/mapping/mapping_params.hpp"
#include "semmap/mapping/offline_mapper.hpp"
#include "semmap/mapping/scan_sources.hpp"
#include "semmap/mapping/trajectory_metrics.hpp"

namespace {

namespace fs = std::filesystem;
using semmap::CarmenLog;
using semmap::Trajectory;
using Clock = std::chrono::steady_clock;

constexpr double kMaxRangeM = 50.0;  // as `semmap map --carmen`
constexpr double kAllowedAteRatio = 1.5;
std::string params_file;  // --params

struct Variant {
  std::string name;
  std::function<void(CarmenLog&)> apply;
};

std::vector<Variant> variants() {
  return {
      {"stamps constant",
       [](CarmenLog& log) {
         for (auto& s : log.front_scans) s.stamp_s = log.front_scans.front().stamp_s;
       }},
      {"stamps 0",
       [](CarmenLog& log) {
         for (auto& s : log.front_scans) s.stamp_s = 0.0;
       }},
      {"stamps jittered +-0.5 s",
       [](CarmenLog& log) {
         std::mt19937 rng(1);
         std::uniform_real_distribution<double> jitter(-0.5, 0.5);
         for (auto& s : log.front_scans) s.stamp_s += jitter(rng);
       }},
      {"every second scan dropped",
       [](CarmenLog& log) {
         std::vector<semmap::LaserScan2D> kept;
         for (std::size_t i = 0; i < log.front_scans.size(); i += 2) kept.push_back(log.front_scans[i]);
         log.front_scans = std::move(kept);
       }},
      {"5 % of beams at max range",
       [](CarmenLog& log) {
         std::mt19937 rng(2);
         std::bernoulli_distribution pick(0.05);
         for (auto& s : log.front_scans) {
           for (auto& r : s.ranges_m) {
             if (pick(rng)) r = static_cast<float>(kMaxRangeM);
           }
         }
       }},
  };
}

struct Outcome {
  double ate_m = 0.0;
  double rpe5_m = 0.0;
  double seconds = 0.0;
  std::size_t scans = 0;
  std::vector<std::string> warnings;
};

// Maps the log as written to `path` and scores it against the log's own FLASER poses by scan order.
Outcome map_and_score(const CarmenLog& log, const fs::path& path) {
  semmap::write_carmen(path.string(), log);
  const auto source = semmap::mapping::open_carmen(path.string(), kMaxRangeM);
  Outcome outcome;
  outcome.warnings = source->warnings();
  const auto start = Clock::now();
  semmap::mapping::MappingOptions mapping = semmap::mapping::planar_laser_defaults();
  if (!params_file.empty()) semmap::mapping::read_mapping_params(params_file, mapping);
  const semmap::mapping::MappingResult result = semmap::mapping::run_mapping(*source, mapping);
  outcome.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  // Stamps by input index on both sides: the scan order is the only pairing a broken stamp leaves.
  Trajectory estimate = result.scan_poses;
  for (std::size_t i = 0; i < estimate.size(); ++i) {
    estimate[i].stamp_ns = static_cast<std::int64_t>(result.scan_input_indices[i]) * 1'000'000'000;
  }
  Trajectory reference = semmap::mapping::carmen_laser_poses(log);
  for (std::size_t i = 0; i < reference.size(); ++i) reference[i].stamp_ns = static_cast<std::int64_t>(i) * 1'000'000'000;
  semmap::mapping::TrajectoryEvaluationOptions options;
  options.matching = semmap::mapping::PoseMatching::kStamp;
  options.alignment = semmap::mapping::TrajectoryAlignment::kSE2;
  const auto evaluation = semmap::mapping::evaluate_trajectory(estimate, reference, options);
  outcome.ate_m = evaluation.ate.translation_m.rmse;
  outcome.rpe5_m = evaluation.rpe_delta.translation_m.mean;
  outcome.scans = log.front_scans.size();
  return outcome;
}

}  // namespace

int main(int argc, char** argv) {
  fs::path out = "/tmp/laser2d_robustness";
  std::string only, variant_filter;
  for (int i = 1; i < argc; ++i) {
    const std::string_view a = argv[i];
    if (a == "--only" && i + 1 < argc) {
      only = argv[++i];
    } else if (a == "--out" && i + 1 < argc) {
      out = argv[++i];
    } else if (a == "--params" && i + 1 < argc) {
      params_file = argv[++i];
    } else if (a == "--variant" && i + 1 < argc) {
      variant_filter = argv[++i];
    } else {
      std::printf("usage: laser2d_robustness_bench [--only NAME] [--out DIR] [--params FILE] [--variant TEXT]\n");
      return 2;
    }
  }
  const fs::path data = fs::path(SEMMAP_SOURCE_DIR) / ".." / "shared" / "data" / "laser2d";
  if (!fs::exists(data / "intel-corrected.log.gz")) {
    std::printf("laser2d_robustness_bench: skipped, real data absent (%s not found)\n", data.string().c_str());
    return 0;
  }
  fs::create_directories(out);
  std::printf("laser2d_robustness_bench: 2D defaults with loop closure; a variant passes at ATE <= %.1fx the clean run's\n",
              kAllowedAteRatio);
  int passed = 0, total = 0;
  std::string summary;
  for (const std::string name : {"intel", "freiburg-079", "aces", "orebro", "csail", "fhw"}) {
    if (!only.empty() && only != name) continue;
    const fs::path log_path = data / (name + "-corrected.log.gz");
    if (!fs::exists(log_path)) continue;
    const CarmenLog original = semmap::read_carmen(log_path.string());
    std::printf("\n### %s\n\n| input | scans | ATE rmse m | ratio to clean | RPE 5 m mean m | time s | result |\n|---|---|---|---|---|---|---|\n",
                name.c_str());
    const Outcome clean = map_and_score(original, out / (name + "_clean.log"));
    std::printf("| as recorded | %zu | %.3f | 1.00 | %.3f | %.1f | |\n", clean.scans, clean.ate_m, clean.rpe5_m, clean.seconds);
    std::fflush(stdout);
    for (const Variant& variant : variants()) {
      if (variant.name.find(variant_filter) == std::string::npos) continue;
      CarmenLog changed = original;
      variant.apply(changed);
      const Outcome o = map_and_score(changed, out / (name + "_variant.log"));
      const double ratio = clean.ate_m > 0 ? o.ate_m / clean.ate_m : 0.0;
      const bool ok = o.ate_m <= kAllowedAteRatio * clean.ate_m;
      passed += ok;
      ++total;
      std::printf("| %s | %zu | %.3f | %.2f | %.3f | %.1f | %s |\n", variant.name.c_str(), o.scans, o.ate_m, ratio, o.rpe5_m,
                  o.seconds, ok ? "pass" : "FAIL");
      std::fflush(stdout);
      if (!ok) summary += "  " + name + ": " + variant.name + " (" + std::to_string(ratio).substr(0, 4) + "x)\n";
    }
    fs::remove(out / (name + "_clean.log"));
    fs::remove(out / (name + "_variant.log"));
  }
  std::printf("\n%d of %d variants within %.1fx of the clean ATE\n%s", passed, total, kAllowedAteRatio, summary.c_str());
  return 0;
}
