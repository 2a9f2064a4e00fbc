// interceptsim particle POLICY.json --out DIR [--config YAML] [--no-plots]
// The paper's simplified simulation (Eq. partcle_sim_model) from its six initial states, the
// policy fed the true c_z and a fixed c_z: DIR/particle.json, DIR/traj_*.csv, DIR/map_*.csv and
// PNGs (trajectories over the D maps) drawn by isim_reports.method_maps.
#include <sstream>

#include "method_command.hpp"

namespace {

isim::cli::Registrar reg{isim::cli::MakeMethodCommand(
    {"particle", "Simplified simulation (paper Eq. partcle_sim_model), true and fixed c_z",
     [](const auto& file, const auto& cfg, const auto& log) {
       return isim::policy::method::RunPaperParticle(file, cfg, log);
     },
     {"particle_trajectories.png"},
     [](const nlohmann::json& doc) {
       std::ostringstream os;
       os << "max final |pbar| true c_z " << doc["summary"]["true"]["max_final_abs_p"].get<double>()
          << ", fixed c_z " << doc["summary"]["fixed"]["max_final_abs_p"].get<double>();
       return os.str();
     }})};

}  // namespace
