// semmap-launch: starts the components of a headless YAML config and supervises them.
//   semmap-launch CONFIG.yaml            run it (Ctrl-C stops everything cleanly)
//   semmap-launch --check CONFIG.yaml    validate it and exit
//   semmap-launch --list-components      the component types this build knows
// Exit codes: 0 success, 1 a component failed for good, 2 a bad or unreadable config or usage.
#include <CLI/CLI.hpp>

#include <iostream>

#include "builtin_components.hpp"
#include "launcher.hpp"
#include "semmap/runtime/participant.hpp"

int main(int argc, char** argv) {
  semmap::launcher::block_launcher_signals();
  CLI::App app{"semmap-launch: run semmap components from a headless YAML config"};
  std::string config_path;
  bool check = false;
  bool list = false;
  std::string run_component;
  int control_fd = -1;
  app.add_option("config", config_path, "launch config (YAML), e.g. config/demo.yaml");
  app.add_flag("--check", check, "validate the config (components' params included) and exit");
  app.add_flag("--list-components", list, "list the known component types and exit");
  app.add_option("--run-component", run_component, "internal: run one ROBOT/NAME of the config in this process")
      ->group("");
  app.add_option("--control-fd", control_fd, "internal: pipe to the supervising launcher")->group("");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }

  const auto registry = semmap::launcher::builtin_components();
  if (list) {
    for (const auto& type : registry.types()) std::cout << type << "\t" << registry.description(type) << "\n";
    return 0;
  }
  if (config_path.empty()) {
    std::cerr << "semmap-launch: no config given (try: semmap-launch config/demo.yaml, or --help)\n";
    return 2;
  }

  semmap::launcher::LaunchConfig config;
  try {
    config = semmap::launcher::read_launch_config(config_path, registry, run_component);
    semmap::runtime::effective_domain_id(config.dds);  // a bad $SEMMAP_DOMAIN_ID is a config error too
  } catch (const std::exception& e) {
    std::cerr << "semmap-launch: " << e.what() << "\n";
    return 2;
  }
  if (check) {
    std::cout << config_path << ": OK (" << config.components.size() << " component(s))\n";
    return 0;
  }
  try {
    if (!run_component.empty()) return semmap::launcher::run_single_component(config, run_component, control_fd);
    return semmap::launcher::run_launch(config);
  } catch (const std::exception& e) {
    // Construction errors at the edge (e.g. DDS could not start) end here, once.
    std::cerr << "semmap-launch: " << e.what() << "\n";
    return 1;
  }
}
