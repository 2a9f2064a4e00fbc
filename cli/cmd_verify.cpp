// interceptsim verify POLICY.json --out DIR [--config YAML] [--no-plots]
// Almost-Lyapunov check of a trained case-study policy: DIR/verify.json, DIR/map_*.csv, and the
// PNG maps drawn by the reports/ package (isim_reports.method_maps) with /usr/bin/python3.
#include <sstream>

#include "method_command.hpp"

namespace {

isim::cli::Registrar reg{isim::cli::MakeMethodCommand(
    {"verify", "Almost-Lyapunov verification of a trained policy: sgn D over the RoI, maps",
     [](const auto& file, const auto& cfg, const auto& log) {
       return isim::policy::method::VerifyPaperIbvs(file, cfg, log);
     },
     {"verify_maps.png", "verify_all_maps.png"},
     [](const nlohmann::json& doc) {
       std::ostringstream os;
       os << "violation fraction x " << doc["violation_fraction"]["x"].get<double>() << ", y "
          << doc["violation_fraction"]["y"].get<double>();
       return os.str();
     }})};

}  // namespace
