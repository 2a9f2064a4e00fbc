#include "method_command.hpp"

#include <filesystem>
#include <iostream>
#include <memory>

#include <CLI/CLI.hpp>

#include "isim/base/atomic_file.hpp"
#include "isim/base/errors.hpp"
#include "isim/base/yaml_archive.hpp"
#include "reports_plot.hpp"

namespace isim::cli {

namespace {

namespace m = isim::policy::method;

struct MethodOptions {
  std::string policy, out, config;
  std::string python = "/usr/bin/python3";
  bool no_plots = false, quiet = false;
};

// The policy file's config, with the threads/verify/particle sections of --config if given.
m::PaperIbvsConfig EffectiveConfig(const m::PolicyFile& file, const std::string& config_path) {
  m::PaperIbvsConfig cfg = m::ConfigFromPolicy(file);
  if (config_path.empty()) return cfg;
  const auto over = LoadYamlFile<m::PaperIbvsConfig>(config_path);
  cfg.threads = over.threads;
  cfg.verify = over.verify;
  cfg.particle = over.particle;
  try {
    m::Validate(cfg);
  } catch (const InputError& e) {
    throw InputError(config_path + ": " + e.what());
  }
  return cfg;
}

}  // namespace

CommandSpec MakeMethodCommand(MethodCommand command) {
  auto c = std::make_shared<MethodCommand>(std::move(command));
  return {c->name, c->description, [c](CLI::App* app) -> CommandRun {
            auto o = std::make_shared<MethodOptions>();
            app->add_option("policy", o->policy, "Policy file (JSON) from `interceptsim train`")->required();
            app->add_option("--out", o->out, "Output folder")->required();
            app->add_option("--config", o->config,
                            "YAML whose threads/verify/particle sections replace the policy file's");
            app->add_option("--python", o->python, "Interpreter for the plots")->capture_default_str();
            app->add_flag("--no-plots", o->no_plots, "Write CSV/JSON only");
            app->add_flag("--quiet", o->quiet, "No progress on stderr");
            if (c->add_options) c->add_options(app);
            return [c, o]() -> int {
              namespace fs = std::filesystem;
              const m::PolicyFile file = m::LoadPolicyFile(o->policy);
              const m::PaperIbvsConfig cfg = EffectiveConfig(file, o->config);
              const m::LogFn log = [o](const std::string& s) {
                if (!o->quiet) std::cerr << s << std::endl;
              };
              EnsureDirectory(o->out);
              m::MethodOutput result = c->run(file, cfg, log);
              const fs::path dir(o->out);
              for (const auto& [name, csv] : result.csv_files) WriteFileAtomic((dir / name).string(), csv);
              const std::string json_path = (dir / (c->name + ".json")).string();
              WriteFileAtomic((dir / "config.yaml").string(), ToYamlString(cfg));
              WriteFileAtomic(json_path, result.doc.dump(1) + "\n");
              if (!o->no_plots) {
                RunReportsPlot(o->python, "method_maps", {c->name, o->out});
                nlohmann::json plots = nlohmann::json::array();
                for (const std::string& png : c->plots) {
                  if (!fs::exists(dir / png)) throw std::runtime_error("plotting did not produce " + png);
                  plots.push_back(png);
                }
                result.doc["plots"] = plots;
                WriteFileAtomic(json_path, result.doc.dump(1) + "\n");
              }
              if (!o->quiet) std::cerr << c->name << ": " << c->summary(result.doc) << "; wrote " << json_path << std::endl;
              return 0;
            };
          }};
}

}  // namespace isim::cli
