// semmap: the offline tools, one subcommand per capability, for users with recorded data and no DDS.
// Each subcommand lives in tools/<name>.cpp.
#include <CLI/CLI.hpp>

#include <iostream>
#include <vector>

#include "semmap/core/config.hpp"
#include "semmap/core/io_error.hpp"
#include "tools/tool.hpp"

int main(int argc, char** argv) {
  CLI::App app{"semmap: unsupervised semantic mapping for warehouse robot fleets (offline tools)"};
  app.require_subcommand(1);
  const std::vector<semmap::tools::Tool> tools = {
      semmap::tools::add_synth_scans(app),
      semmap::tools::add_info(app),
      semmap::tools::add_simulate(app),
      semmap::tools::add_map(app),
      semmap::tools::add_register(app),
      semmap::tools::add_optimize(app),
      semmap::tools::add_occupancy(app),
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
