// interceptsim: the thin CLI. Parses arguments, calls library functions, maps exceptions to
// exit codes (0 ok, 1 runtime failure, 2 bad input).
#include <algorithm>
#include <iostream>
#include <map>

#include <CLI/CLI.hpp>

#include "command_registry.hpp"
#include "isim/base/errors.hpp"

namespace isim::cli {
std::vector<CommandSpec>& Commands() {
  static std::vector<CommandSpec> commands;
  return commands;
}
}  // namespace isim::cli

int main(int argc, char** argv) {
  CLI::App app{"InterceptSim: closed-loop simulation and evaluation of IBVS multicopter interception"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "interceptsim 0.1.0");
  auto& cmds = isim::cli::Commands();
  std::sort(cmds.begin(), cmds.end(), [](const auto& a, const auto& b) { return a.name < b.name; });
  std::map<CLI::App*, isim::cli::CommandRun> runs;
  for (const auto& c : cmds) {
    CLI::App* sub = app.add_subcommand(c.name, c.description);
    runs[sub] = c.setup(sub);
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }
  try {
    for (auto& [sub, run] : runs)
      if (sub->parsed()) return run();
  } catch (const isim::InputError& e) {
    std::cerr << "interceptsim: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "interceptsim: failure: " << e.what() << "\n";
    return 1;
  }
  return 1;
}
