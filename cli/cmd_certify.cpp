// interceptsim certify POLICY.json --out DIR [--axis x|y|both] [--epsilon E] [--max-depth N]
//   [--time-limit S] [--jobs N] [--split score|widest] [--bounds ibp|crown|ibp+crown]
//   [--config YAML] [--no-plots]
// Sound certificate of the Lyapunov condition over the whole RoI (branch and bound):
// DIR/certify.json, DIR/boxes.csv, DIR/certify_map_*.csv and DIR/certify_maps.png.
#include <map>
#include <memory>
#include <sstream>

#include <CLI/CLI.hpp>

#include "isim/base/format.hpp"
#include "isim/policy/method/paper_ibvs_certify.hpp"
#include "method_command.hpp"

namespace {

namespace m = isim::policy::method;

struct CertifyCli {
  std::string axis = "both", split = "score", bounds = "ibp+crown";
  m::CertifyOptions certify;
};

m::PaperCertifyOptions Options(const CertifyCli& o) {
  m::PaperCertifyOptions p;
  p.certify = o.certify;
  if (o.axis == "x") p.axes = {m::Axis::kX};
  if (o.axis == "y") p.axes = {m::Axis::kY};
  p.certify.split = o.split == "widest" ? m::SplitRule::kWidest : m::SplitRule::kScore;
  p.bounds = o.bounds == "ibp" ? m::MlpBoundMethod::kIbp : o.bounds == "crown" ? m::MlpBoundMethod::kCrown
                                                                              : m::MlpBoundMethod::kBoth;
  return p;
}

const auto cli = std::make_shared<CertifyCli>();

isim::cli::Registrar reg{isim::cli::MakeMethodCommand(
    {"certify", "Sound certificate of the Lyapunov condition over the whole RoI: safe/violating/undecided boxes",
     [](const auto& file, const auto& cfg, const auto& log) {
       return m::CertifyPaperIbvs(file, cfg, Options(*cli), log);
     },
     {"certify_maps.png"},
     [](const nlohmann::json& doc) {
       std::ostringstream os;
       const char* sep = "";
       for (const auto& [ax, a] : doc["axes"].items()) {
         os << sep << ax << ": safe " << isim::FormatFixed(100 * a["safe_fraction"].get<double>(), 3)
            << " %, violating " << isim::FormatFixed(100 * a["violating_fraction"].get<double>(), 3)
            << " %, undecided " << isim::FormatFixed(100 * a["undecided_fraction"].get<double>(), 3) << " %";
         sep = "; ";
       }
       return os.str();
     },
     [](CLI::App* app) {
       CertifyCli& o = *cli;
       app->add_option("--axis", o.axis, "Which axis' network to certify")
           ->check(CLI::IsMember({"x", "y", "both"}))->capture_default_str();
       app->add_option("--epsilon", o.certify.epsilon,
                       "Excluded neighbourhood of the equilibrium, |pbar| < epsilon (default: one pixel, 1/640)")
           ->check(CLI::PositiveNumber)->capture_default_str();
       app->add_option("--max-depth", o.certify.max_depth, "Bisections of a root box before it is left undecided")
           ->check(CLI::Range(0, 200))->capture_default_str();
       app->add_option("--time-limit", o.certify.time_limit_s, "Seconds per axis; then the rest is undecided")
           ->check(CLI::PositiveNumber)->capture_default_str();
       app->add_option("--jobs", o.certify.jobs, "Worker threads (the result does not depend on it)")
           ->check(CLI::Range(1, 256))->capture_default_str();
       app->add_option("--split", o.split, "Which state to split: largest score (its effect on D's bound) or widest")
           ->check(CLI::IsMember({"score", "widest"}))->capture_default_str();
       app->add_option("--bounds", o.bounds, "Network bounds: interval propagation, CROWN, or the tighter of both")
           ->check(CLI::IsMember({"ibp", "crown", "ibp+crown"}))->capture_default_str();
     }})};

}  // namespace
