// interceptsim verify POLICY.json --out DIR [--config YAML] [--no-plots]
// Almost-Lyapunov check of a trained case-study policy: DIR/verify.json, DIR/map_*.csv, and the
// PNG maps drawn by the reports/ package (isim_reports.method_maps) with /usr/bin/python3.
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "command_registry.hpp"
#include "isim/policy/method/paper_ibvs.hpp"
#include "isim/policy/method/util.hpp"
#include "isim/scenarios/yaml_archive.hpp"
#include "isim/sim/errors.hpp"

extern char** environ;

namespace isim::cli {

// Runs `python -m isim_reports.<module> <args...>` with PYTHONPATH = <source>/reports; returns
// normally on success, throws std::runtime_error with a clear message otherwise. Shared with
// cmd_particle.cpp.
void RunReportsPlot(const std::string& python, const std::string& module,
                    const std::vector<std::string>& args) {
  if (::access(python.c_str(), X_OK) != 0)
    throw std::runtime_error("cannot run the plotting interpreter '" + python +
                             "' (install python3-matplotlib, or pass --no-plots)");
  const std::string reports = std::string(ISIM_SOURCE_DIR) + "/reports";
  std::vector<std::string> env;
  std::string pythonpath = reports;
  for (char** e = environ; *e; ++e) {
    const std::string kv(*e);
    if (kv.rfind("PYTHONPATH=", 0) == 0) {
      if (kv.size() > 11) pythonpath += ":" + kv.substr(11);
    } else {
      env.push_back(kv);
    }
  }
  env.push_back("PYTHONPATH=" + pythonpath);
  env.push_back("MPLBACKEND=Agg");
  std::vector<std::string> argv_s = {python, "-m", "isim_reports." + module};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv, envp;
  for (auto& s : argv_s) argv.push_back(s.data());
  argv.push_back(nullptr);
  for (auto& s : env) envp.push_back(s.data());
  envp.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawn(&pid, python.c_str(), nullptr, nullptr, argv.data(), envp.data()) != 0)
    throw std::runtime_error("cannot start " + python);
  int status = 0;
  if (waitpid(pid, &status, 0) < 0) throw std::runtime_error("waiting for " + python + " failed");
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return;
  if (WIFEXITED(status) && WEXITSTATUS(status) == 3)
    throw std::runtime_error("plotting needs matplotlib for " + python +
                             " (Debian: apt-get install python3-matplotlib), or pass --no-plots");
  throw std::runtime_error("plotting failed: " + python + " -m isim_reports." + module +
                           " exited with status " +
                           std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1));
}

}  // namespace isim::cli

namespace {

namespace m = isim::policy::method;

struct VerifyOptions {
  std::string policy, out, config;
  std::string python = "/usr/bin/python3";
  bool no_plots = false, quiet = false;
};

isim::cli::Registrar reg{
    "verify", "Almost-Lyapunov verification of a trained policy: sgn D over the RoI, maps",
    [](CLI::App* app) {
      auto o = std::make_shared<VerifyOptions>();
      app->add_option("policy", o->policy, "Policy file (JSON) from `interceptsim train`")->required();
      app->add_option("--out", o->out, "Output folder")->required();
      app->add_option("--config", o->config,
                      "YAML whose threads/verify/particle sections replace the policy file's");
      app->add_option("--python", o->python, "Interpreter for the plots")->capture_default_str();
      app->add_flag("--no-plots", o->no_plots, "Write CSV/JSON only");
      app->add_flag("--quiet", o->quiet, "No progress on stderr");
      return [o]() -> int {
        namespace fs = std::filesystem;
        const m::PolicyFile file = m::LoadPolicyFile(o->policy);
        m::PaperIbvsConfig cfg = m::ConfigFromPolicy(file);
        if (!o->config.empty()) {
          const auto over = isim::scenarios::LoadYamlFile<m::PaperIbvsConfig>(o->config);
          cfg.threads = over.threads;
          cfg.verify = over.verify;
          cfg.particle = over.particle;
          try {
            m::Validate(cfg);
          } catch (const isim::InputError& e) {
            throw isim::InputError(o->config + ": " + e.what());
          }
        }
        const m::LogFn log = [o](const std::string& s) {
          if (!o->quiet) std::cerr << s << std::endl;
        };
        nlohmann::json doc = m::VerifyPaperIbvs(file, cfg, o->out, log);
        m::WriteFileAtomic((fs::path(o->out) / "config.yaml").string(), isim::scenarios::ToYamlString(cfg));
        m::WriteFileAtomic((fs::path(o->out) / "verify.json").string(), doc.dump(1) + "\n");
        if (!o->no_plots) {
          isim::cli::RunReportsPlot(o->python, "method_maps", {"verify", o->out});
          nlohmann::json plots = nlohmann::json::array();
          for (const std::string png : {"verify_maps.png", "verify_all_maps.png"}) {
            if (!fs::exists(fs::path(o->out) / png))
              throw std::runtime_error("plotting did not produce " + png);
            plots.push_back(png);
          }
          doc["plots"] = plots;
          m::WriteFileAtomic((fs::path(o->out) / "verify.json").string(), doc.dump(1) + "\n");
        }
        if (!o->quiet)
          std::cerr << "verify: violation fraction x " << doc["violation_fraction"]["x"].get<double>()
                    << ", y " << doc["violation_fraction"]["y"].get<double>() << "; wrote "
                    << (fs::path(o->out) / "verify.json").string() << std::endl;
        return 0;
      };
    }};

}  // namespace
