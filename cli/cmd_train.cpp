// interceptsim train CONFIG.yaml --out POLICY.json [--datasets DIR]
// The paper's method for the case study: dataset search (Eq. searchingdatacondition) and LibTorch
// training of the two axis networks; writes the JSON policy file. Progress on stderr.
#include <chrono>
#include <filesystem>
#include <iostream>
#include <memory>

#include <CLI/CLI.hpp>

#include "command_registry.hpp"
#include "isim/base/stopwatch.hpp"
#include "isim/policy/method/paper_ibvs.hpp"
#include "isim/base/atomic_file.hpp"
#include "isim/base/yaml_archive.hpp"
#include "isim/base/errors.hpp"

namespace {

namespace m = isim::policy::method;

struct TrainOptions {
  std::string config, out, datasets;
  bool quiet = false;
};

isim::cli::Registrar reg{
    "train", "Paper's method: Lyapunov-condition dataset search + network training -> policy JSON",
    [](CLI::App* app) {
      auto o = std::make_shared<TrainOptions>();
      app->add_option("config", o->config, "Training config (YAML), e.g. policy/configs/paper_ibvs_train.yaml")
          ->required();
      app->add_option("--out", o->out, "Policy file to write (JSON)")->required();
      app->add_option("--datasets", o->datasets, "Also write dataset_x.csv and dataset_y.csv here");
      app->add_flag("--quiet", o->quiet, "No progress on stderr");
      return [o]() -> int {
        const auto t0 = std::chrono::steady_clock::now();
        if (const std::string kind = isim::FileKind(o->config);
            !kind.empty() && kind != isim::kTrainingDocument)
          throw isim::InputError(o->config + ": this is " + kind + ", not a training config (YAML, e.g. "
                                 "policy/configs/paper_ibvs_train.yaml)");
        m::PaperIbvsConfig cfg = isim::LoadYamlFile<m::PaperIbvsConfig>(o->config);
        try {
          m::Validate(cfg);
        } catch (const isim::InputError& e) {
          throw isim::InputError(o->config + ": " + e.what());
        }
        const m::LogFn log = [o](const std::string& s) {
          if (!o->quiet) std::cerr << "train: " << s << std::endl;
        };
        const m::PaperTrainOutput out = m::TrainPaperIbvs(cfg, log);
        namespace fs = std::filesystem;
        const fs::path out_path(o->out);
        if (out_path.has_parent_path()) fs::create_directories(out_path.parent_path());
        isim::WriteFileAtomic(o->out, m::DumpPolicyJson(out.policy));
        if (!o->datasets.empty()) {
          fs::create_directories(o->datasets);
          isim::WriteFileAtomic((fs::path(o->datasets) / "dataset_x.csv").string(),
                             m::DatasetToCsv(out.dataset_x, "paper_ibvs_x"));
          isim::WriteFileAtomic((fs::path(o->datasets) / "dataset_y.csv").string(),
                             m::DatasetToCsv(out.dataset_y, "paper_ibvs_y"));
        }
        const double s = isim::SecondsSince(t0);
        if (!o->quiet) std::cerr << "train: wrote " << o->out << " in " << s << " s" << std::endl;
        return 0;
      };
    }};

}  // namespace
