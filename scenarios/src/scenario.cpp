#include "isim/scenarios/scenario.hpp"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <vector>

#include "isim/base/data_dir.hpp"
#include "isim/base/yaml_archive.hpp"
#include "isim/base/units.hpp"
#include "isim/base/errors.hpp"
#include "isim/base/format.hpp"
#include "isim/render/target_detector.hpp"

namespace isim::scenarios {

namespace fs = std::filesystem;

namespace {


// The places a vehicle file named in a scenario is looked for, in order: relative to the
// scenario's folder, then to the data folder's scenarios/ (isim::DataDir(): the source tree, or
// the installed data; so `vehicles/paper_quad.yaml` works from anywhere).
std::vector<std::string> VehicleCandidates(const std::string& scenario_path, const std::string& name) {
  const fs::path p(name);
  if (p.is_absolute()) return {name};
  return {(fs::path(scenario_path).parent_path() / p).lexically_normal().string(),
          (fs::path(DataDir()) / "scenarios" / p).string()};
}

// The vehicle file `v` (the scenario's `vehicle:` scalar) names; InputError at the key naming
// every place looked at when it is none of them.
std::string ResolveVehiclePath(const std::string& scenario_path, const YAML::Node& v) {
  const std::vector<std::string> candidates = VehicleCandidates(scenario_path, v.Scalar());
  std::string looked;
  for (const std::string& c : candidates) {
    std::error_code ec;  // e.g. a name too long for the file system: not there
    if (fs::is_regular_file(c, ec)) return c;
    looked += (looked.empty() ? "" : ", ") + c;
  }
  throw InputError(Where(scenario_path, v) + ": key 'vehicle': vehicle file '" + v.Scalar() +
                   "' not found (looked for " + looked + ")");
}

// "file:line:col" of the node at dotted `key` ("a.b[2].c") in `root`, or of its deepest
// ancestor there (a default value has no line of its own); the file alone without a document.
std::string Locate(const std::string& file, const YAML::Node& root, const std::string& key) {
  if (!root.IsMap()) return file;
  YAML::Node cur;
  cur.reset(root);
  std::string rest = key;
  while (!rest.empty()) {
    const std::size_t dot = rest.find('.');
    std::string part = rest.substr(0, dot);
    rest = dot == std::string::npos ? "" : rest.substr(dot + 1);
    int index = -1;
    if (const std::size_t br = part.find('['); br != std::string::npos) {
      index = std::atoi(part.c_str() + br + 1);
      part.resize(br);
    }
    if (!cur.IsMap() || !cur[part]) break;
    YAML::Node next = cur[part];
    cur.reset(next);
    if (index >= 0) {
      if (!cur.IsSequence() || index >= static_cast<int>(cur.size())) break;
      YAML::Node el = cur[index];
      cur.reset(el);
    }
  }
  return Where(file, cur);
}

// The checks of ValidateScenario; each failure is a FieldError keyed as the scenario file is.
void CheckScenario(const Scenario& s) {
  double prev = -1;
  for (std::size_t i = 0; i < s.commands.size(); ++i) {
    if (s.commands[i].t_s <= prev)
      throw FieldError("commands[" + std::to_string(i) + "].t_s", "command times must increase strictly");
    prev = s.commands[i].t_s;
  }
  const auto& px4 = s.vehicle.px4;
  if (px4.MPC_THR_MIN >= px4.MPC_THR_MAX) throw FieldError("controller.MPC_THR_MIN", "must be below MPC_THR_MAX");
  if (px4.MPC_THR_HOVER <= px4.MPC_THR_MIN || px4.MPC_THR_HOVER >= px4.MPC_THR_MAX)
    throw FieldError("controller.MPC_THR_HOVER", "must lie between MPC_THR_MIN and MPC_THR_MAX");
  const double hover = s.vehicle.params.HoverCommand();
  if (!(hover < 1.0))
    throw FieldError("vehicle", "the rotors cannot lift this vehicle (hover command " + std::to_string(hover) + " >= 1)");
  try {
    sim::ValidateTargetMotionConfig(s.target.motion);
  } catch (const FieldError& e) {
    throw FieldError("target.motion." + e.key(), e.reason());
  }
  render::ValidateCameraConfig(s.camera);
  ValidateDatasetConfig(s.dataset);
  render::ValidateSceneConfig(s.scene);
  try {
    render::ValidateDetectorConfig(s.sensor.detector);
    render::ValidateCameraEffectsConfig(s.sensor.effects, s.camera);
    render::ValidateTrackerConfig(s.sensor.tracker);
    if (s.sensor.effects.any() && s.sensor.source != "render")
      throw FieldError("effects", "camera effects need sensor.source 'render'");
  } catch (const FieldError& e) {
    throw FieldError("sensor." + e.key(), e.reason());
  }
  // The camera runs on the loops' common tick: a whole number of hertz within the loops' range.
  const double cam_rate = s.camera.rate_hz;
  if (!(cam_rate >= 1.0 && cam_rate <= 10000.0) || cam_rate != std::round(cam_rate))
    throw FieldError("camera.rate_hz", "must be a whole number of hertz in [1, 10000], got " + ExactNumber(cam_rate));
  try {
    (void)sim::BaseRateHz(s.rates, std::vector<int>{static_cast<int>(cam_rate), 1});
  } catch (const InputError&) {
    throw FieldError("rates", "the least common multiple of the loop rates and camera.rate_hz exceeds 1 MHz; "
                              "choose rates with a smaller common multiple");
  }
  // The files the policy loads.
  const std::string dir = fs::path(s.source_path).parent_path().string();
  auto need_file = [](const std::string& key, const std::string& given, const std::string& resolved,
                      const std::string& what) {
    if (given.empty()) throw FieldError(key, "missing: the " + what);
    std::error_code ec;
    if (!fs::is_regular_file(resolved, ec))
      throw FieldError(key, "file not found: '" + given + "'" + (given == resolved ? "" : " (looked for " + resolved + ")"));
  };
  // The learned detector's network: there, readable by cv::dnn, its output fitting the layout
  // at the configured input size (checked once per distinct model and size per process).
  const auto& det = s.sensor.detector;
  if (det.type == "onnx") {
    const std::string model = render::DetectorModelPath(det, dir);
    need_file("sensor.detector.model", det.model, model, "detector network file (ONNX)");
    try {
      render::CheckDetectorModel(model, det);
    } catch (const InputError& e) {
      throw FieldError("sensor.detector.model", e.what());
    }
  }
  // The policy's files (the registry's table), then the checks across its params' fields.
  for (const policy::PolicyFileRef& f : policy::PolicyFiles(s.policy.params, dir))
    need_file("policy.params." + f.key, f.given, f.resolved, f.what);
  try {
    policy::ValidatePolicyParams(s.policy.params);
  } catch (const FieldError& e) {
    throw FieldError("policy.params." + e.key(), e.reason());
  }
}

}  // namespace

void ValidateScenario(const Scenario& s, const YAML::Node& root) {
  try {
    CheckScenario(s);
  } catch (const FieldError& e) {
    throw InputError(Locate(s.source_path, root, e.key()) + ": key '" + e.key() + "': " + e.reason());
  }
}

Scenario LoadScenarioFromNode(const YAML::Node& root, const std::string& path) {
  if (!root.IsMap()) throw InputError(Where(path, root) + ": a scenario file must be a mapping");
  // The wrong kind of file: say which, and what takes it.
  const std::string kind = DocumentKind(root);
  if (kind == kPolicyDocument)
    throw InputError(path + ": this is " + kind + ", not a scenario file (YAML); to fly this policy, give a "
                     "scenario and the policy file with --policy (e.g. interceptsim fly "
                     "scenarios/paper_balloon_15ms.yaml --policy " + path + ")");
  if (kind == kTrainingDocument)
    throw InputError(path + ": this is " + kind + " for `interceptsim train`, not a scenario file (YAML)");
  Scenario s;
  YamlReader::ReadStruct(path, root, "", &s);
  s.source_path = path;
  // Vehicle: a file name or an inline mapping; then the scenario's controller overrides.
  const YAML::Node v = root["vehicle"];
  if (!v) {
    throw InputError(path + ": key 'vehicle': missing (a vehicle file such as "
                     "vehicles/paper_quad.yaml, or an inline mapping)");
  } else if (v.IsScalar()) {
    const std::string vpath = ResolveVehiclePath(path, v);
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
    const bool read = policy::VisitPolicyParams(&s.policy.params, false, [&](auto* p) {
      YamlReader::ReadStruct(path, params, key, p);
      return true;
    });
    if (!read)
      throw InputError(Where(path, params) + ": key 'policy.params': policy type '" + s.policy.type() +
                       "' takes no params");
  }
  ValidateScenario(s, root);
  return s;
}

void OverridePolicy(Scenario* s, const std::string& file, const std::string& option) {
  if (!s->policy.present())
    throw InputError(option + " " + file + ": " + s->source_path + " has no policy to replace (policy.type: none, "
                     "scripted commands); give a scenario with a policy");
  std::error_code ec;
  const std::string path = fs::absolute(file, ec).lexically_normal().string();
  const std::string ext = fs::path(file).extension().string();
  if (ext == ".json") {
    policy::PaperNnParams p;
    if (const auto* own = std::get_if<policy::PaperNnParams>(&s->policy.params)) p = *own;
    p.policy_file = path;
    s->policy.params = p;
  } else if (ext == ".pt") {
    policy::TorchScriptParams p;
    p.path = path;
    s->policy.params = p;
  } else if (ext == ".so") {
    policy::PluginParams p;
    p.path = path;
    s->policy.params = p;
  } else {
    throw InputError(option + " " + file + ": expected a policy file (.json), a TorchScript module (.pt) or a "
                     "plug-in (.so)");
  }
  try {
    CheckScenario(*s);
  } catch (const FieldError& e) {
    throw InputError(option + " " + file + ": key '" + e.key() + "': " + e.reason());
  }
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
  policy::VisitPolicyParams(&s.policy.params, false, [&](const auto* p) {
    out["policy"]["params"] = ToYamlNode(*p);
    return true;
  });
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
