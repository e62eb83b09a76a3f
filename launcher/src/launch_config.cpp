#include "launch_config.hpp"

#include <set>

#include "semmap/core/bounded_file.hpp"
#include "semmap/core/format.hpp"
#include "semmap/core/io_error.hpp"
#include "semmap/core/output_guard.hpp"
#include "semmap/core/robot_id.hpp"
#include "semmap/runtime/dds_config.hpp"

namespace semmap::launcher {

std::optional<OptionError> RestartPolicy::Validate() const {
  if (auto e = require_in_range("max_restarts", max_restarts, 0, kMaxRestarts)) return e;
  if (auto e = require_positive("backoff_initial_s", backoff_initial_s)) return e;
  if (auto e = require_in_range("backoff_initial_s", backoff_initial_s, 0.0, kMaxWaitS)) return e;
  if (backoff_max_s < backoff_initial_s) {
    return OptionError{"backoff_max_s", "must be >= backoff_initial_s (got " + format_number(backoff_max_s) + ")"};
  }
  if (auto e = require_in_range("backoff_max_s", backoff_max_s, 0.0, kMaxWaitS)) return e;
  if (auto e = require_positive("reset_after_s", reset_after_s)) return e;
  if (auto e = require_in_range("reset_after_s", reset_after_s, 0.0, kMaxWaitS)) return e;
  return std::nullopt;
}


namespace {

runtime::DdsSettings read_dds(const config::Node& root) {
  if (auto node = root.optional_child("dds")) {
    runtime::DdsSettings dds = runtime::read_dds_settings(*node);
    if (!dds.profiles_file.empty()) {
      try {
        checked_file_size(dds.profiles_file);  // exists, a regular file, readable: now, not when DDS starts
      } catch (const ParseError& e) {
        node->fail("profiles_file", "cannot read the DDS profiles: " + std::string(e.what()));
      }
    }
    return dds;
  }
  return {};
}

}  // namespace

LaunchConfig read_launch_config(const std::string& path, const runtime::ComponentRegistry& registry,
                                const std::string& only_component) {
  const config::Node root = config::Node::load_file(path);
  LaunchConfig config;
  config.path = path;
  config.dds = read_dds(root);
  if (auto launch = root.optional_child("launch")) {
    config.run_until_done = launch->optional_list<std::string>("run_until_done", {});
    config.linger_s = launch->optional("linger_s", config.linger_s);
    launch->check(require_in_range("linger_s", config.linger_s, 0.0, kMaxWaitS));
    if (auto restart = launch->optional_child("restart")) {
      RestartPolicy& r = config.restart;
      r.max_restarts = restart->optional("max_restarts", r.max_restarts);
      r.backoff_initial_s = restart->optional("backoff_initial_s", r.backoff_initial_s);
      r.backoff_max_s = restart->optional("backoff_max_s", r.backoff_max_s);
      r.reset_after_s = restart->optional("reset_after_s", r.reset_after_s);
      restart->check(r.Validate());
    }
  }

  if (auto limits = root.optional_child("limits")) config::read_resource_limits(*limits, config.limits);
  // The process's limits from here on: components' readers, algorithms and DDS readers use them.
  set_default_resource_limits(config.limits);

  std::set<std::string> robot_ids;
  std::set<std::string> full_names;
  std::vector<std::pair<std::string, config::Node>> params_of;  // "robot/name" -> params, for out_dir
  for (const config::Node& robot : root.required_children("robots")) {
    const std::string robot_id = robot.required<std::string>("id");
    if (const auto problem = robot_id_problem(robot_id)) robot.fail("id", *problem);
    if (!robot_ids.insert(robot_id).second) robot.fail("id", "robot '" + robot_id + "' is listed twice");
    for (const config::Node& node : robot.required_children("components")) {
      ComponentSpec spec;
      spec.robot_id = robot_id;
      spec.type = node.required<std::string>("type");
      spec.name = node.optional<std::string>("name", spec.type);
      const std::string process = node.optional<std::string>("process", "inline");
      if (process != "inline" && process != "own") {
        node.fail("process", "must be inline (a thread of the launcher) or own (a process of its own), got " + process);
      }
      spec.own_process = process == "own";
      if (!full_names.insert(spec.full_name()).second) {
        node.fail("name", "component '" + spec.full_name() + "' is listed twice (give it another name)");
      }
      try {
        spec.configured = registry.create(spec.type);
      } catch (const std::invalid_argument& e) {
        node.fail("type", e.what());
      }
      if (!only_component.empty() && spec.full_name() != only_component) {
        node.skip("params");
        config.components.push_back(std::move(spec));
        continue;
      }
      const std::optional<config::Node> params = node.optional_child("params");
      spec.configured->configure(params ? *params : config::Node::from_string("{}", node.where("params")));
      if (params) params_of.emplace_back(spec.full_name(), *params);
      config.components.push_back(std::move(spec));
    }
  }
  if (config.components.empty()) root.fail("robots", "no components to run");
  for (std::size_t i = 0; i < config.run_until_done.size(); ++i) {
    if (!full_names.count(config.run_until_done[i])) {
      root.required_child("launch").fail("run_until_done", "'" + config.run_until_done[i] +
                                                               "' is not a component of this config (robot/name)");
    }
  }
  root.check_all_keys_used();

  // Output folders: refused now when they cannot be created or written, not after the run. Only
  // components that read out_dir got this far with one (check_all_keys_used), so reading it again
  // here interprets nothing new. Nothing is created.
  for (const auto& [full_name, params] : params_of) {
    if (!params.has("out_dir")) continue;
    const std::string dir = params.resolve_path(params.required<std::string>("out_dir"));
    if (const auto problem = folder_write_problem(dir)) params.fail("out_dir", *problem);
    config.output_dirs.emplace_back(full_name, dir);
  }
  return config;
}

}  // namespace semmap::launcher
