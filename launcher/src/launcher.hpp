#pragma once
// Runs a launch config: inline components as threads of this process, the others as supervised
// child processes; stops everything on SIGINT/SIGTERM/SIGHUP or when the run_until_done set has finished.

#include "launch_config.hpp"

namespace semmap::launcher {

// Blocks SIGINT, SIGTERM, SIGHUP and SIGCHLD in the calling thread (and so in every thread started
// after it); the launcher waits for them with sigtimedwait. Ignores SIGPIPE (a closed stdout or
// stderr drops the writes, it does not end the run). Call first thing in main.
void block_launcher_signals();

// Returns the process exit code: 0 when every component ended well, 1 when one failed for good.
int run_launch(LaunchConfig& config);

// Runs one component of the config in this process (the child side of process: own).
// Returns the exit code: 0 after a clean stop, 1 when the component failed.
int run_single_component(LaunchConfig& config, const std::string& full_name, int control_fd);

}  // namespace semmap::launcher
