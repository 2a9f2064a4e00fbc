// The commands that run the paper's method on a trained policy file, `verify`, `particle` and
// `certify`: the same options (policy, --out, --config, --python, --no-plots, --quiet), the same
// config override, and the same outputs (DIR/config.yaml, the method's CSV tables, DIR/<kind>.json
// and the PNGs the reports package draws). Only the method function, its own options, the plots
// and the summary line differ.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "command_registry.hpp"
#include "isim/policy/method/paper_ibvs.hpp"

namespace isim::cli {

struct MethodCommand {
  std::string name;         // subcommand and result file stem: DIR/<name>.json
  std::string description;  // --help line
  std::function<policy::method::MethodOutput(const policy::method::PolicyFile&,
                                             const policy::method::PaperIbvsConfig&,
                                             const policy::method::LogFn&)>
      run;
  std::vector<std::string> plots;  // PNGs isim_reports.method_maps <name> must produce
  // The closing stderr line's figures, from the result document.
  std::function<std::string(const nlohmann::json&)> summary;
  // Optional: the command's own options (their values reach `run` through what it captures).
  std::function<void(CLI::App*)> add_options = nullptr;
};

// Registers the subcommand.
CommandSpec MakeMethodCommand(MethodCommand command);

}  // namespace isim::cli
