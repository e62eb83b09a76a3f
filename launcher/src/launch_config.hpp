#pragma once
// The launcher's configuration: DDS settings, the run policy, and the robots with their components.
// Reading it validates everything, components' params included (each component's configure()
// runs on a throwaway instance), and fails on the first unknown key.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "semmap/core/config.hpp"
#include "semmap/core/resource_limits.hpp"
#include "semmap/runtime/dds_settings.hpp"
#include "semmap/runtime/registry.hpp"

namespace semmap::launcher {

// The longest wait the launcher accepts (back-off, linger, reset): a day. A larger value would
// overflow the steady clock's duration when added to now (1e300 s restarted at once).
inline constexpr double kMaxWaitS = 86400.0;
// The most restarts of one component (a bound that keeps a crash loop finite).
inline constexpr int kMaxRestarts = 1000;

struct RestartPolicy {
  int max_restarts = 5;            // restarts of one own-process component before it has failed for good
  double backoff_initial_s = 0.5;  // s before the first restart; doubles each time
  double backoff_max_s = 10.0;     // s, the longest wait between restarts
  double reset_after_s = 30.0;     // s; a process that ran this long starts again from the first back-off

  std::optional<OptionError> Validate() const;
};

struct ComponentSpec {
  std::string robot_id;
  std::string name;        // unique within the robot; defaults to the type
  std::string type;        // a registered component type
  bool own_process = false;
  std::unique_ptr<runtime::Component> configured;  // configured from params, ready to start inline

  std::string full_name() const { return robot_id + "/" + name; }
};

struct LaunchConfig {
  std::string path;
  runtime::DdsSettings dds;
  RestartPolicy restart;
  std::vector<std::string> run_until_done;  // "robot/name" of components whose completion ends the run
  double linger_s = 1.0;                    // s between the last of those finishing and the stop
  std::vector<ComponentSpec> components;
  // The top-level limits: section (docs/configuration.md); the defaults when absent.
  ResourceLimits limits;
  // Every component's out_dir (resolved), each checked at read time that it can be created and
  // written: "robot/name" -> folder.
  std::vector<std::pair<std::string, std::string>> output_dirs;
};


// Throws config::ConfigError (naming file, line and key) for anything invalid: besides the keys and
// values, the files the config names must exist (dds.profiles_file; worlds and sites are read by
// the components' configure) and every out_dir must be a folder that can be created and written.
// only_component ("robot/name", for the child of process: own): configure that component alone;
// the others' params are not interpreted (their configure may check folders the parent holds).
LaunchConfig read_launch_config(const std::string& path, const runtime::ComponentRegistry& registry,
                                const std::string& only_component = "");

}  // namespace semmap::launcher
