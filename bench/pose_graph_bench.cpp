// Pose-graph benchmark: the SE-Sync objective reached on the standard g2o datasets, against the
// optima published by SE-Sync (Rosen et al., IJRR 2019), and the time of today's optimiser against
// the path of 2026-12-14 (chi2 stage always, autodiff SE-Sync stage on (t, quaternion), Ceres
// function tolerance 1e-12) in the same run, so the ratio holds on a loaded machine.
// iters: Ceres iterations (each stage also counts its iteration 0, the initial evaluation) before,
// LM steps now. Prints a markdown table. Usage: pose_graph_bench [--only NAME] [--no-baseline]
// Exit code 1 when a dataset fails to load or optimise, or its new f is more than 0.1 % above f*
// (or above the baseline's f where none is published).
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <string>
#include <vector>

#include "semmap/core/g2o.hpp"
#include "semmap/pose_graph/pose_graph_optimizer.hpp"

namespace {

struct Dataset {
  const char* file;
  double published;  // <= 0: none published
  bool also_as_given;
};

using semmap::pose_graph::OptimizationResult;
using semmap::pose_graph::OptimizerOptions;

// The optimiser as it was up to 2026-12-14.
OptimizerOptions baseline_options(OptimizerOptions::Init init) {
  OptimizerOptions o;
  o.init = init;
  o.chi2_stage = OptimizerOptions::Chi2Stage::kOn;
  o.se_sync_function_tolerance = 1e-12;
  o.analytic_jacobians = false;
  return o;
}

std::string stages(const OptimizationResult& r) { return r.chi2_stage_ran ? "chi2+SE-Sync" : "SE-Sync"; }

}  // namespace

int main(int argc, char** argv) {
  std::string only;
  bool baseline = true;
  for (int a = 1; a < argc; ++a) {
    if (std::strcmp(argv[a], "--only") == 0 && a + 1 < argc) {
      only = argv[++a];
    } else if (std::strcmp(argv[a], "--no-baseline") == 0) {
      baseline = false;
    } else {
      std::fprintf(stderr, "usage: pose_graph_bench [--only NAME] [--no-baseline]\n");
      return 2;
    }
  }
  const std::filesystem::path dir = std::filesystem::path(SEMMAP_SOURCE_DIR) / ".." / "shared" / "data" / "pose_graphs";
  if (!std::filesystem::exists(dir)) {
    std::printf("pose_graph_bench: %s not found, nothing to do\n", dir.string().c_str());
    return 0;
  }
  const std::vector<Dataset> datasets = {
      {"intel.g2o", 5.235e1, false},          {"MIT.g2o", -1, false},
      {"manhattan.g2o", 6.432e3, true},       {"parking-garage.g2o", 1.263e0, false},
      {"sphere2500.g2o", 1.687e3, true},      {"smallGrid3D.g2o", -1, false},
      {"tinyGrid3D.g2o", -1, false}};
  std::printf("| dataset | init | poses/edges | init f | stages before → now | f before | f now | published f* | gap %% "
              "| ms before (init + solve) | ms now (init + solve) | ratio now/before | iters before/now |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  int failures = 0;
  for (const Dataset& d : datasets) {
    if (!only.empty() && std::string(d.file).find(only) == std::string::npos) continue;
    for (int pass = 0; pass < (d.also_as_given ? 2 : 1); ++pass) {
      try {
        const semmap::PoseGraph graph = semmap::read_g2o((dir / d.file).string());
        const auto init = pass == 0 ? OptimizerOptions::Init::kChordal : OptimizerOptions::Init::kAsGiven;
        OptimizationResult before;
        if (baseline) before = semmap::pose_graph::optimize(graph, baseline_options(init));
        OptimizerOptions options;
        options.init = init;
        const OptimizationResult now = semmap::pose_graph::optimize(graph, options);
        // Gap to f*, or where none is published to the baseline's f (marked "vs before").
        std::string published = "—", gap = "—";
        char buf[64];
        if (d.published > 0) {
          std::snprintf(buf, sizeof buf, "%.4g", d.published);
          published = buf;
          const double g = 100.0 * (now.final_se_sync - d.published) / d.published;
          std::snprintf(buf, sizeof buf, "%+.3f", g);
          gap = buf;
          if (g > 0.1) ++failures;
        } else if (baseline) {
          const double g = 100.0 * (now.final_se_sync - before.final_se_sync) / before.final_se_sync;
          std::snprintf(buf, sizeof buf, "%+.4f vs before", g);
          gap = buf;
          if (g > 0.1) ++failures;
        }
        const double ms_before = before.init_time_ms + before.time_ms, ms_now = now.init_time_ms + now.time_ms;
        std::string before_f = "—", before_ms = "—", ratio = "—", before_stages = "—";
        if (baseline) {
          std::snprintf(buf, sizeof buf, "%.6g", before.final_se_sync);
          before_f = buf;
          std::snprintf(buf, sizeof buf, "%.0f + %.0f", before.init_time_ms, before.time_ms);
          before_ms = buf;
          std::snprintf(buf, sizeof buf, "%.3f", ms_now / ms_before);
          ratio = buf;
          before_stages = stages(before);
        }
        std::printf("| %s | %s | %zu/%zu | %.6g | %s → %s | %s | %.6g | %s | %s | %s | %.0f + %.0f | %s | %d/%d |\n", d.file,
                    pass == 0 ? "chordal" : "as given (odometry)", graph.vertices.size(), graph.edges.size(),
                    now.initial_se_sync, before_stages.c_str(), stages(now).c_str(), before_f.c_str(), now.final_se_sync,
                    published.c_str(), gap.c_str(), before_ms.c_str(), now.init_time_ms, now.time_ms, ratio.c_str(),
                    before.iterations, now.iterations);
        std::fflush(stdout);
      } catch (const std::exception& e) {
        std::printf("| %s | error: %s |\n", d.file, e.what());
        ++failures;
      }
    }
  }
  std::printf("\nGap to the published f* (rounded to 4 digits: |gap| < 0.05 %% is within rounding), or to the "
              "baseline's f where none is published. before: chi2 stage always, autodiff SE-Sync stage on (t, q), "
              "tolerance 1e-12 (the optimiser up to 2026-12-14); now: the defaults.\n");
  return failures == 0 ? 0 : 1;
}
