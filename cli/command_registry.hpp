// Subcommand registry for the interceptsim CLI. Each cmd_*.cpp registers one subcommand:
//
//   static isim::cli::Registrar reg{"fly", "Fly one scenario", [](CLI::App* app) {
//     auto opts = std::make_shared<Options>();
//     app->add_option("scenario", opts->path)->required();
//     return [opts]() -> int { ...; return 0; };
//   }};
//
// The returned closure runs after parsing. It returns the exit code; InputError thrown from it
// exits 2 (bad input), any other exception exits 1 (runtime failure).
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace isim::cli {

using CommandRun = std::function<int()>;
using CommandSetup = std::function<CommandRun(CLI::App*)>;

struct CommandSpec {
  std::string name;
  std::string description;
  CommandSetup setup;
};

std::vector<CommandSpec>& Commands();

struct Registrar {
  Registrar(std::string name, std::string description, CommandSetup setup) {
    Commands().push_back({std::move(name), std::move(description), std::move(setup)});
  }
  explicit Registrar(CommandSpec spec) { Commands().push_back(std::move(spec)); }
};

}  // namespace isim::cli
