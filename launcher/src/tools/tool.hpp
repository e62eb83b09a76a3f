#pragma once
// One offline subcommand of `semmap`: add_* registers its options on the app and returns the
// subcommand with the function that runs it once parsed. Exit codes: 0 success, 1 failure while
// running, 2 bad input (a usage error, or a file or option that is rejected).
#include <CLI/CLI.hpp>

#include <functional>
#include <memory>
#include <vector>

#include "semmap/core/resource_limits.hpp"

namespace semmap::tools {

struct Tool {
  CLI::App* command = nullptr;
  std::function<int()> run;
};

// The limits of this run: the defaults, or those of `semmap --limits FILE.yaml`.
ResourceLimits& cli_limits();

Tool add_synth_scans(CLI::App& app);
Tool add_info(CLI::App& app);
Tool add_simulate(CLI::App& app);
Tool add_generate_world(CLI::App& app);
Tool add_map(CLI::App& app);
Tool add_register(CLI::App& app);
Tool add_optimize(CLI::App& app);
Tool add_occupancy(CLI::App& app);
Tool add_eval_shelves(CLI::App& app);
Tool add_eval_trajectory(CLI::App& app);
Tool add_shelves(CLI::App& app);
Tool add_storage(CLI::App& app);
Tool add_eval_storage(CLI::App& app);
Tool add_places(CLI::App& app);
Tool add_declutter(CLI::App& app);
Tool add_eval_declutter(CLI::App& app);
Tool add_flow(CLI::App& app);

}  // namespace semmap::tools
