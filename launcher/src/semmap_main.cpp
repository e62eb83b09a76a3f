// semmap: the offline tools, one subcommand per capability, for users with recorded data and no DDS.
// Each subcommand lives in tools/<name>.cpp.
#include <signal.h>

#include <CLI/CLI.hpp>

#include <iostream>
#include <vector>

#include "semmap/core/config.hpp"
#include "semmap/core/io_error.hpp"
#include "tools/tool.hpp"

namespace semmap::tools {

ResourceLimits& cli_limits() {
  static ResourceLimits limits;
  return limits;
}

}  // namespace semmap::tools

int main(int argc, char** argv) {
  // `semmap ... | head -2`: a closed stdout drops the rest of the printing; the run still finishes
  // and writes its outputs (SIGPIPE would end it at the first print).
  ::signal(SIGPIPE, SIG_IGN);
  CLI::App app{"semmap: unsupervised semantic mapping for warehouse robot fleets (offline tools)"};
  app.require_subcommand(1);
  std::string limits_path;
  app.add_option("--limits", limits_path,
                 "YAML raising (or lowering) the resource limits: max_file_bytes, max_decompressed_bytes, "
                 "max_grid_cells, max_cloud_points, max_elements (docs/configuration.md); before the subcommand");
  const std::vector<semmap::tools::Tool> tools = {
      semmap::tools::add_synth_scans(app),
      semmap::tools::add_info(app),
      semmap::tools::add_simulate(app),
      semmap::tools::add_generate_world(app),
      semmap::tools::add_map(app),
      semmap::tools::add_register(app),
      semmap::tools::add_optimize(app),
      semmap::tools::add_occupancy(app),
      semmap::tools::add_eval_trajectory(app),
      semmap::tools::add_shelves(app),
      semmap::tools::add_eval_shelves(app),
      semmap::tools::add_storage(app),
      semmap::tools::add_eval_storage(app),
      semmap::tools::add_declutter(app),
      semmap::tools::add_eval_declutter(app),
      semmap::tools::add_flow(app),
      semmap::tools::add_places(app),
  };
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  try {
    if (!limits_path.empty()) {
      const semmap::config::Node root = semmap::config::Node::load_file(limits_path);
      semmap::config::read_resource_limits(root, semmap::tools::cli_limits());
      // Every reader and algorithm of this run, not only the tools' own reads.
      semmap::set_default_resource_limits(semmap::tools::cli_limits());
    }
    for (const auto& tool : tools) {
      if (*tool.command) return tool.run();
    }
  } catch (const semmap::config::ConfigError& e) {
    std::cerr << "semmap: " << e.what() << "\n";
    return 2;
  } catch (const semmap::ParseError& e) {
    std::cerr << "semmap: " << e.what() << "\n";
    return 2;
  } catch (const std::invalid_argument& e) {  // the libraries' "this input or option is rejected"
    std::cerr << "semmap: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "semmap: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
