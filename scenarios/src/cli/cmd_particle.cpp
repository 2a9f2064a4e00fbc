// interceptsim particle POLICY.json --out DIR [--config YAML] [--no-plots]
// The paper's simplified simulation (Eq. partcle_sim_model) from its six initial states, the
// policy fed the true c_z and a fixed c_z: DIR/particle.json, DIR/traj_*.csv, DIR/map_*.csv and
// PNGs (trajectories over the D maps) drawn by isim_reports.method_maps.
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

struct ParticleOptions {
  std::string policy, out, config;
  std::string python = "/usr/bin/python3";
  bool no_plots = false, quiet = false;
};

isim::cli::Registrar reg{
    "particle", "Simplified simulation (paper Eq. partcle_sim_model), true and fixed c_z",
    [](CLI::App* app) {
      auto o = std::make_shared<ParticleOptions>();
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
        nlohmann::json doc = m::RunPaperParticle(file, cfg, o->out, log);
        m::WriteFileAtomic((fs::path(o->out) / "config.yaml").string(), isim::scenarios::ToYamlString(cfg));
        m::WriteFileAtomic((fs::path(o->out) / "particle.json").string(), doc.dump(1) + "\n");
        if (!o->no_plots) {
          isim::cli::RunReportsPlot(o->python, "method_maps", {"particle", o->out});
          const std::string png = "particle_trajectories.png";
          if (!fs::exists(fs::path(o->out) / png))
            throw std::runtime_error("plotting did not produce " + png);
          doc["plots"] = {png};
          m::WriteFileAtomic((fs::path(o->out) / "particle.json").string(), doc.dump(1) + "\n");
        }
        if (!o->quiet)
          std::cerr << "particle: max final |pbar| true c_z "
                    << doc["summary"]["true"]["max_final_abs_p"].get<double>() << ", fixed c_z "
                    << doc["summary"]["fixed"]["max_final_abs_p"].get<double>() << "; wrote "
                    << (fs::path(o->out) / "particle.json").string() << std::endl;
        return 0;
      };
    }};

}  // namespace
