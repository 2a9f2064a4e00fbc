// interceptsim verify POLICY.json --out DIR [--config YAML] [--no-plots]
// Almost-Lyapunov check of a trained case-study policy: DIR/verify.json, DIR/map_*.csv, and the
// PNG maps drawn by the reports/ package (isim_reports.method_maps) with /usr/bin/python3.
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "command_registry.hpp"
#include "reports_plot.hpp"
#include "isim/policy/method/paper_ibvs.hpp"
#include "isim/policy/method/util.hpp"
#include "isim/scenarios/yaml_archive.hpp"
#include "isim/sim/errors.hpp"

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
