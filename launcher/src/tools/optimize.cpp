// semmap optimize: pose-graph optimisation of a g2o file (semmap::pose_graph::optimize), written
// back as g2o. The output is written to OUT.tmp and renamed, so a failure never leaves a partial OUT.
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <system_error>

#include <nlohmann/json.hpp>

#include "semmap/core/g2o.hpp"
#include "semmap/core/io_error.hpp"
#include "semmap/pose_graph/initialization.hpp"
#include "semmap/pose_graph/pose_graph_optimizer.hpp"
#include "tool_outputs.hpp"
#include "tool.hpp"

namespace semmap::tools {
namespace {

using semmap::pose_graph::OptimizerOptions;

struct OptimizeArgs {
  std::string in;
  std::string out;
  std::string init = "chordal";
  bool robust = false;
  int max_iterations = OptimizerOptions{}.max_iterations;
  bool json = false;
};

const std::map<std::string, OptimizerOptions::Init>& init_kinds() {
  static const std::map<std::string, OptimizerOptions::Init> kinds = {
      {"chordal", OptimizerOptions::Init::kChordal},
      {"spanning-tree", OptimizerOptions::Init::kSpanningTree},
      {"as-given", OptimizerOptions::Init::kAsGiven}};
  return kinds;
}

int run_optimize(const OptimizeArgs& args) {
  const char* const me = "semmap optimize: ";
  check_outputs({{"in", args.in}}, {{"--out", args.out}});
  OptimizerOptions options;
  options.init = init_kinds().at(args.init);
  options.robust_loss = args.robust;
  options.max_iterations = args.max_iterations;
  if (auto e = options.Validate()) {
    std::cerr << me << "--" << (e->field == "max_iterations" ? std::string("max-iterations") : e->field) << ": "
              << e->rule << "\n";
    return 2;
  }

  PoseGraph graph;
  try {
    graph = read_g2o(args.in);
  } catch (const ParseError& e) {
    std::cerr << me << e.what() << "\n";
    return 2;
  }
  for (const std::string& warning : graph.warnings) std::cerr << me << "warning: " << warning << "\n";
  try {
    pose_graph::check_pose_graph(graph);  // before the progress line: reject a bad graph at once
  } catch (const std::invalid_argument& e) {
    std::cerr << me << args.in << ": " << e.what() << "\n";
    return 2;
  }
  const bool planar = graph.kind == PoseGraph::Kind::kSE2;
  std::cerr << me << graph.vertices.size() << " vertices, " << graph.edges.size() << " edges ("
            << (planar ? "se2" : "se3") << "), " << args.init << " initialisation ..." << std::endl;

  pose_graph::OptimizationResult r;
  try {
    r = pose_graph::optimize(graph, options);
  } catch (const std::invalid_argument& e) {
    std::cerr << me << args.in << ": " << e.what() << "\n";
    return 2;
  }

  try {
    write_output_file(args.out, [&](const std::string& path) { write_g2o(path, r.graph); });
  } catch (const std::exception& e) {
    std::cerr << me << args.out << ": cannot write the result: " << e.what() << "\n";
    return 1;
  }

  if (args.json) {
    nlohmann::ordered_json j;
    j["vertices"] = graph.vertices.size();
    j["edges"] = graph.edges.size();
    j["kind"] = planar ? "se2" : "se3";
    // The chi2 stage is skipped after a chordal start (it only moves away from the SE-Sync optimum):
    // its costs are then null, not 0.
    j["chi2_stage_ran"] = r.chi2_stage_ran;
    j["initial_cost"] = r.chi2_stage_ran ? nlohmann::ordered_json(r.initial_cost) : nlohmann::ordered_json(nullptr);
    j["final_cost"] = r.chi2_stage_ran ? nlohmann::ordered_json(r.final_cost) : nlohmann::ordered_json(nullptr);
    j["initial_se_sync"] = r.initial_se_sync;
    j["final_se_sync"] = r.final_se_sync;
    j["iterations"] = r.iterations;
    j["converged"] = r.converged;
    j["init_time_ms"] = r.init_time_ms;
    j["time_ms"] = r.time_ms;
    std::cout << j.dump() << "\n";  // nlohmann prints doubles with the shortest round-trip form
    return 0;
  }
  std::cout << std::setprecision(std::numeric_limits<double>::max_digits10);
  std::cout << args.in << ": " << graph.vertices.size() << " vertices, " << graph.edges.size() << " edges ("
            << (planar ? "2D" : "3D") << ")\n";
  if (r.chi2_stage_ran) {
    std::cout << "chi2 cost (1/2 sum e^T I e, g2o's error" << (args.robust ? ", Huber on loop closures" : "")
              << "): initial " << r.initial_cost << ", final " << r.final_cost << "\n";
    std::cout << "SE-Sync objective f: initial " << r.initial_se_sync << ", after the chi2 stage " << r.stage1_se_sync
              << ", final " << r.final_se_sync << "\n";
  } else {
    std::cout << "chi2 stage skipped (after a chordal start it only moves away from the SE-Sync optimum)\n";
    std::cout << "SE-Sync objective f: initial " << r.initial_se_sync << ", final " << r.final_se_sync << "\n";
  }
  std::cout << std::setprecision(6);
  std::cout << r.iterations << " iterations, converged " << (r.converged ? "yes" : "no") << ", " << args.init
            << " initialisation " << r.init_time_ms << " ms, optimisation " << r.time_ms << " ms\n";
  std::cout << "wrote " << args.out << "\n";
  return 0;
}

}  // namespace

Tool add_optimize(CLI::App& app) {
  auto* command = app.add_subcommand(
      "optimize", "optimise a g2o pose graph (chi2 stage, then the SE-Sync objective) and write the result as g2o");
  auto args = std::make_shared<OptimizeArgs>();
  command->add_option("in", args->in, "input pose graph (.g2o, 2D or 3D)")->required();
  command->add_option("--out", args->out, "output pose graph (.g2o); written only on success")->required();
  command
      ->add_option("--init", args->init,
                   "initial guess: chordal (chordal-relaxation rotations, then linear translations), spanning-tree "
                   "(composition of measurements from the anchor) or as-given (the file's estimates; vertices "
                   "without a VERTEX line get the spanning-tree guess)")
      ->check(CLI::IsMember({"chordal", "spanning-tree", "as-given"}))
      ->capture_default_str();
  command->add_flag("--robust", args->robust, "Huber loss on loop closures (edges between non-consecutive ids)");
  command->add_option("--max-iterations", args->max_iterations, "Ceres iterations per stage")->capture_default_str();
  command->add_flag("--json", args->json,
                    "print one JSON object: vertices, edges, kind, chi2_stage_ran, initial_cost, final_cost (chi2; null "
                    "when the stage was skipped), initial_se_sync, final_se_sync (SE-Sync f), iterations, converged, "
                    "init_time_ms, time_ms");
  return {command, [=] { return run_optimize(*args); }};
}

}  // namespace semmap::tools
