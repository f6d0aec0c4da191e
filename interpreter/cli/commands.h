// The spbd subcommands: each adds itself to the CLI11 app and returns its exit status.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>

namespace spbd::cli {

// Exit statuses shared by every subcommand (documented in the README).
inline constexpr int kExitOk = 0;
inline constexpr int kExitDiagnostics = 1;  // the program (or world) has errors
inline constexpr int kExitUsage = 2;        // bad arguments, unreadable files

using Run = std::function<int()>;

Run add_check(CLI::App& app);
Run add_fmt(CLI::App& app);
Run add_sim(CLI::App& app);
Run add_run(CLI::App& app);
Run add_repl(CLI::App& app);
Run add_demo(CLI::App& app);
Run add_edit(CLI::App& app);
Run add_studio(CLI::App& app);
Run add_ros(CLI::App& app);

}  // namespace spbd::cli
