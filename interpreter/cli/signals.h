// SIGINT and SIGTERM for the subcommands that move a robot (run, demo record): the first
// asks the command to end as stopped (the robot told to stop, the trace ended), a second
// ends the process at once (SA_RESETHAND). SIGPIPE is ignored: a trace piped into a
// program that ends (spbd run ... | head) must not kill spbd with the robot moving.
#pragma once

namespace spbd::cli {

// Installs the handlers; call before opening a robot, so that Ctrl-C while connecting is seen.
void stop_on_signals();
// The signal that asked to stop (SIGINT, SIGTERM), or 0.
int stop_signal();

}  // namespace spbd::cli
