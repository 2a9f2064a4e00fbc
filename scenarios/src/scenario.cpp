#include "isim/scenarios/scenario.hpp"

#include <cmath>
#include <filesystem>

#include "isim/base/yaml_archive.hpp"
#include "isim/base/units.hpp"
#include "isim/base/errors.hpp"

namespace isim::scenarios {

namespace fs = std::filesystem;

namespace {


// Finds a vehicle file named in a scenario: relative to the scenario's folder first, then to
// the source tree's scenarios/ folder (so `vehicles/paper_quad.yaml` works from anywhere).
std::string ResolveVehiclePath(const std::string& scenario_path, const std::string& name) {
  const fs::path p(name);
  if (p.is_absolute()) return name;
  const fs::path beside = fs::path(scenario_path).parent_path() / p;
  std::error_code ec;  // e.g. a name too long for the file system: not there (fs::exists threw)
  if (fs::exists(beside, ec)) return beside.lexically_normal().string();
  const fs::path tree = fs::path(ISIM_SOURCE_DIR) / "scenarios" / p;
  if (fs::exists(tree, ec)) return tree.string();
  return beside.lexically_normal().string();  // reported as missing by the loader
}

}  // namespace

void ValidateScenario(const Scenario& s, const YAML::Node& root) {
  double prev = -1;
  for (std::size_t i = 0; i < s.commands.size(); ++i) {
    if (s.commands[i].t_s <= prev)
      throw InputError((root.IsMap() ? Where(s.source_path, root["commands"][i]) : s.source_path) + ": key 'commands[" +
                       std::to_string(i) + "].t_s': command times must increase strictly");
    prev = s.commands[i].t_s;
  }
  const auto& px4 = s.vehicle.px4;
  if (px4.MPC_THR_MIN >= px4.MPC_THR_MAX)
    throw InputError(s.source_path + ": key 'px4.MPC_THR_MIN': must be below MPC_THR_MAX");
  if (px4.MPC_THR_HOVER <= px4.MPC_THR_MIN || px4.MPC_THR_HOVER >= px4.MPC_THR_MAX)
    throw InputError(s.source_path +
                     ": key 'px4.MPC_THR_HOVER': must lie between MPC_THR_MIN and MPC_THR_MAX");
  try {
    render::ValidateCameraConfig(s.camera);
    render::ValidateSceneConfig(s.scene);
  } catch (const InputError& e) {
    throw InputError(s.source_path + ": " + e.what());
  }
  const double cam_rate = s.camera.rate_hz;
  if (std::abs(cam_rate - std::round(cam_rate)) > 1e-9)
    throw InputError(s.source_path + ": key 'camera.rate_hz': must be a whole number of hertz "
                     "(loop ticks are integers of a base rate)");
  const double hover = s.vehicle.params.HoverCommand();
  if (hover >= 1.0)
    throw InputError(s.source_path + ": key 'vehicle': the rotors cannot lift this vehicle (hover "
                     "command " + std::to_string(hover) + " >= 1)");
}

Scenario LoadScenario(const std::string& path) { return LoadScenarioFromNode(LoadYamlNode(path), path); }

Scenario LoadScenarioFromNode(const YAML::Node& root, const std::string& path) {
  if (!root.IsMap()) throw InputError(Where(path, root) + ": a scenario file must be a mapping");
  Scenario s;
  YamlReader::ReadStruct(path, root, "", &s);
  s.source_path = path;
  // Vehicle: a file name or an inline mapping; then the scenario's controller overrides.
  const YAML::Node v = root["vehicle"];
  if (!v) {
    throw InputError(path + ": key 'vehicle': missing (a vehicle file such as "
                     "vehicles/paper_quad.yaml, or an inline mapping)");
  } else if (v.IsScalar()) {
    const std::string vpath = ResolveVehiclePath(path, v.Scalar());
    s.vehicle_source = vpath;
    YamlReader::ReadStruct(vpath, LoadYamlNode(vpath), "", &s.vehicle);
  } else if (v.IsMap()) {
    s.vehicle_source = "inline";
    YamlReader::ReadStruct(path, v, "vehicle", &s.vehicle);
  } else {
    throw InputError(Where(path, v) + ": key 'vehicle': expected a file name or a mapping");
  }
  YamlReader::ReadStruct(path, root["controller"], "controller", &s.vehicle.px4);
  // The policy's params: read into the struct of the chosen type.
  if (root["policy"] && root["policy"]["params"]) {
    const YAML::Node params = root["policy"]["params"];
    const std::string key = "policy.params";
    const std::string& t = s.policy.type;
    if (t == "paper_nn") YamlReader::ReadStruct(path, params, key, &s.policy.paper_nn);
    else if (t == "ibvs") YamlReader::ReadStruct(path, params, key, &s.policy.ibvs);
    else if (t == "pn") YamlReader::ReadStruct(path, params, key, &s.policy.pn);
    else if (t == "pursuit") YamlReader::ReadStruct(path, params, key, &s.policy.pursuit);
    else if (t == "plugin") YamlReader::ReadStruct(path, params, key, &s.policy.plugin);
    else if (t == "torchscript") YamlReader::ReadStruct(path, params, key, &s.policy.torchscript);
    else throw InputError(Where(path, params) + ": key 'policy.params': policy type '" + t +
                          "' takes no params");
  }
  ValidateScenario(s, root);
  return s;
}

std::string ResolvedScenarioYaml(const Scenario& s) {
  YAML::Node body = ToYamlNode(s);
  YAML::Node out(YAML::NodeType::Map);
  out["name"] = body["name"];
  out["description"] = body["description"];
  out["vehicle"] = ToYamlNode(s.vehicle);
  for (const auto& kv : body) {
    const std::string k = kv.first.Scalar();
    if (k != "name" && k != "description") out[k] = kv.second;
  }
  const std::string& t = s.policy.type;
  if (t == "paper_nn") out["policy"]["params"] = ToYamlNode(s.policy.paper_nn);
  else if (t == "ibvs") out["policy"]["params"] = ToYamlNode(s.policy.ibvs);
  else if (t == "pn") out["policy"]["params"] = ToYamlNode(s.policy.pn);
  else if (t == "pursuit") out["policy"]["params"] = ToYamlNode(s.policy.pursuit);
  else if (t == "plugin") out["policy"]["params"] = ToYamlNode(s.policy.plugin);
  else if (t == "torchscript") out["policy"]["params"] = ToYamlNode(s.policy.torchscript);
  return "# Resolved scenario: every default written out; vehicle from " + s.vehicle_source +
         "\n" + EmitYaml(out);
}

sim::RunConfig Scenario::MakeRunConfig() const {
  sim::RunConfig c;
  c.duration_s = duration_s;
  c.rates = rates;
  c.integrator = integrator;
  c.wind_W_mps = wind.velocity_ned_mps;
  c.ground = ground;
  return c;
}

sim::PlantState Scenario::MakeInitialState() const {
  const Eigen::Vector3d rpy = initial.attitude_rpy_deg * kDegToRad;
  sim::PlantState x = sim::HoverState(vehicle.params, initial.position_ned_m, rpy.z());
  x.q_WB = sim::QuatFromRPY(rpy.x(), rpy.y(), rpy.z());
  x.v_W_mps = initial.velocity_ned_mps;
  x.w_B_radps = initial.body_rates_degps * kDegToRad;
  if (!initial.rotors_at_hover) x.rotor.fill(0.0);
  return x;
}

}  // namespace isim::scenarios
