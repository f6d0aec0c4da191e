// spbd: the command line. Each subcommand lives in its own file; this one dispatches.
#include <iostream>

#include "cli/commands.h"

int main(int argc, char** argv) {
  CLI::App app{"spbd: teach a mobile robot a task by demonstration, then play it back.", "spbd"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "spbd 0.1.0");
  app.footer("Run 'spbd COMMAND --help' for a command's options.\n"
             "Exit status: 0 done, 1 the program has errors, 2 bad usage or unreadable files.");
  std::vector<std::pair<CLI::App*, spbd::cli::Run>> commands;
  auto add = [&](auto adder) {
    size_t before = app.get_subcommands({}).size();
    spbd::cli::Run run = adder(app);
    commands.emplace_back(app.get_subcommands({})[before], std::move(run));
  };
  add(spbd::cli::add_check);
  add(spbd::cli::add_fmt);
  add(spbd::cli::add_sim);
  add(spbd::cli::add_run);
  add(spbd::cli::add_repl);
  add(spbd::cli::add_demo);
  add(spbd::cli::add_edit);
  add(spbd::cli::add_studio);
  add(spbd::cli::add_ros);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return spbd::cli::kExitUsage;
  }
  // An exception no part caught is a bug; caught here, so that unwinding runs every
  // destructor on the way (a robot's among them: it stops the robot).
  try {
    for (auto& [sub, run] : commands)
      if (sub->parsed()) return run();
  } catch (const std::exception& e) {
    std::cerr << "spbd: internal error: " << e.what() << "\n";
    return 70;  // EX_SOFTWARE
  }
  return spbd::cli::kExitUsage;
}
