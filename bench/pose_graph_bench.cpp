// Pose-graph benchmark: the SE-Sync objective reached on the standard g2o datasets, against the
// optima published by SE-Sync (Rosen et al., IJRR 2019). Prints a markdown table.
#include <cmath>
#include <cstdio>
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

}  // namespace

int main() {
  using semmap::pose_graph::OptimizerOptions;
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
  std::printf("| dataset | init | poses/edges | init SE-Sync f | f after chi2 stage | final f | published f* | gap %% | time ms (init + solve) | iters |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|\n");
  int failures = 0;
  for (const Dataset& d : datasets) {
    for (int pass = 0; pass < (d.also_as_given ? 2 : 1); ++pass) {
      try {
        const semmap::PoseGraph graph = semmap::read_g2o((dir / d.file).string());
        OptimizerOptions options;
        options.init = pass == 0 ? OptimizerOptions::Init::kChordal : OptimizerOptions::Init::kAsGiven;
        const auto r = semmap::pose_graph::optimize(graph, options);
        std::string published = "—", gap = "—";
        if (d.published > 0) {
          char buf[64];
          std::snprintf(buf, sizeof buf, "%.4g", d.published);
          published = buf;
          std::snprintf(buf, sizeof buf, "%+.3f", 100.0 * (r.final_se_sync - d.published) / d.published);
          gap = buf;
        }
        std::printf("| %s | %s | %zu/%zu | %.6g | %.6g | %.6g | %s | %s | %.0f + %.0f | %d |\n", d.file,
                    pass == 0 ? "chordal" : "as given (odometry)", graph.vertices.size(), graph.edges.size(),
                    r.initial_se_sync, r.stage1_se_sync, r.final_se_sync, published.c_str(), gap.c_str(), r.init_time_ms, r.time_ms,
                    r.iterations);
      } catch (const std::exception& e) {
        std::printf("| %s | error: %s |\n", d.file, e.what());
        ++failures;
      }
    }
  }
  std::printf("\nPublished gap computed against the rounded 4-digit f*; |gap| < 0.05%% is within rounding.\n");
  return failures == 0 ? 0 : 1;
}
