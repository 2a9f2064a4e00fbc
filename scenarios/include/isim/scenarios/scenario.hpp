// A scenario file: vehicle, controller overrides, loop rates, integrator, environment, initial
// state and what commands the vehicle. Loaded with full validation (file, line, key named in
// every error) and written back "resolved" with every default, so a run can be replayed.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <yaml-cpp/yaml.h>

#include "isim/control/px4_params.hpp"
#include "isim/policy/registry.hpp"
#include "isim/render/camera.hpp"
#include "isim/render/scene.hpp"
#include "isim/render/sensor.hpp"
#include "isim/scenarios/dataset_config.hpp"
#include "isim/scenarios/rl_config.hpp"
#include "isim/sim/environment.hpp"
#include "isim/sim/runner.hpp"
#include "isim/sim/vehicle.hpp"

namespace isim::scenarios {

// A vehicle file: physical parameters plus the PX4 parameters of its flight controller.
struct VehicleFile {
  std::string name = "paper_quad";
  sim::VehicleParams params;
  control::Px4Params px4;

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("name", &name);
    params.Serialize(a);
    a->Visit("px4", &px4);
  }
};

struct InitialState {
  Eigen::Vector3d position_ned_m = Eigen::Vector3d(0, 0, -10);
  Eigen::Vector3d velocity_ned_mps = Eigen::Vector3d::Zero();
  Eigen::Vector3d attitude_rpy_deg = Eigen::Vector3d::Zero();
  Eigen::Vector3d body_rates_degps = Eigen::Vector3d::Zero();
  // Rotors start at the hover command (true) or stopped (false).
  bool rotors_at_hover = true;

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("position_ned_m", &position_ned_m, Bounds::Position());
    a->Visit("velocity_ned_mps", &velocity_ned_mps, Bounds::Closed(-100, 100));
    a->Visit("attitude_rpy_deg", &attitude_rpy_deg, Bounds::Closed(-180, 180));
    a->Visit("body_rates_degps", &body_rates_degps);
    a->Visit("rotors_at_hover", &rotors_at_hover);
  }
};

// One step of a scripted command: from t_s on, the given values hold. A NaN (.nan) or an
// omitted value keeps the previous step's value.
struct CommandStep {
  double t_s = 0.0;
  Eigen::Vector3d velocity_ned_mps = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  double yaw_rate_degps = std::numeric_limits<double>::quiet_NaN();

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("t_s", &t_s, Bounds::NonNegative());
    a->Visit("velocity_ned_mps", &velocity_ned_mps, Bounds::AnyOrNaN());
    a->Visit("yaw_rate_degps", &yaw_rate_degps, Bounds::AnyOrNaN());
  }
};

struct WindConfig {
  Eigen::Vector3d velocity_ned_mps = Eigen::Vector3d::Zero();  // mean air velocity
  sim::GustConfig gust;

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("velocity_ned_mps", &velocity_ned_mps);
    a->Visit("gust", &gust);
  }
};

// Early ends of a run besides hit, target passed and ground crash.
struct TerminationConfig {
  double target_lost_s = 2.0;  // no detection for this long after the policy started: "target_lost"

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("target_lost_s", &target_lost_s, Bounds::Positive());
  }
};

// The interception target (a balloon); static for now.
struct TargetConfig {
  bool present = false;
  Eigen::Vector3d position_ned_m = Eigen::Vector3d(40, 0, -20);  // balloon centre
  double radius_m = 0.15;
  sim::TargetMotionConfig motion;  // from position_ned_m at t = 0

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("present", &present);
    a->Visit("position_ned_m", &position_ned_m, Bounds::Position());
    a->Visit("radius_m", &radius_m, Bounds::Size());
    a->Visit("motion", &motion);
  }
};

// Where the onboard computer's distance estimate c_z comes from.
struct PolicyDistanceConfig {
  std::string source = "fixed";  // "fixed" (the paper's deployment), "true", "box_size"
  double fixed_m = 10.0;         // c_z for source "fixed"
  double target_radius_m = 0.15; // balloon radius the box-size estimate assumes

  template <class Archive>
  void Serialize(Archive* a) {
    a->VisitChoice("source", &source, {"fixed", "true", "box_size"});
    a->Visit("fixed_m", &fixed_m, Bounds::Distance());
    a->Visit("target_radius_m", &target_radius_m, Bounds::Size());
  }
};

// What the onboard computer does while it has no detection.
struct PolicyLostConfig {
  double hold_s = 0.5;                  // repeat the last command this long after the last detection
  double search_yaw_rate_degps = 0.0;   // then yaw at this rate ...
  double search_forward_speed_mps = 0.0; // ... flying forward (gimbal z) at this speed

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("hold_s", &hold_s, Bounds::NonNegative());
    a->Visit("search_yaw_rate_degps", &search_yaw_rate_degps, Bounds::Closed(-200, 200));
    a->Visit("search_forward_speed_mps", &search_forward_speed_mps, Bounds::Closed(0, 30));
  }
};

// The onboard policy. type "none" flies the scripted `commands:` instead.
struct PolicyConfig {
  // The kind (policy.type, isim/policy/registry.hpp) and its `params:` (only that kind's are
  // read and written).
  policy::PolicyParams params;
  double start_s = 1.0;             // hover until then, then enter interception
  double forward_speed_mps = 15.0;  // final commanded speed along the gimbal z axis
  double ramp_s = 3.0;              // linear ramp from 0 to forward_speed_mps
  double max_speed_mps = 30.0;      // an action faster than this is a policy_error
  double max_yaw_rate_degps = 200.0;// likewise for |ω_y|
  PolicyDistanceConfig distance;
  PolicyLostConfig lost;

  // policy.type: the kind's name.
  const std::string& type() const { return policy::PolicyKindName(params); }
  bool present() const { return policy::HasPolicy(params); }

  template <class Archive>
  void Serialize(Archive* a) {
    // Reading a type sets the params to that kind's defaults (LoadScenarioFromNode then reads
    // policy.params into them); writing writes the kind's name.
    std::string kind = type();
    a->VisitChoice("type", &kind, policy::PolicyKindNames());
    if (kind != type()) params = policy::DefaultPolicyParams(kind);
    a->Visit("start_s", &start_s, Bounds::NonNegative());
    a->Visit("forward_speed_mps", &forward_speed_mps, Bounds::Closed(0, 30));
    a->Visit("ramp_s", &ramp_s, Bounds::NonNegative());
    a->Visit("max_speed_mps", &max_speed_mps, Bounds::Positive());
    a->Visit("max_yaw_rate_degps", &max_yaw_rate_degps, Bounds::Positive());
    a->Visit("distance", &distance);
    a->Visit("lost", &lost);
    a->Ignore("params");
  }
};

struct Scenario {
  std::string name = "unnamed";
  std::string description;
  std::string source_path;      // the file it was loaded from (not serialised)
  std::string vehicle_source;   // the vehicle file it named, or "inline"
  VehicleFile vehicle;          // with the scenario's controller overrides applied
  double duration_s = 20.0;
  sim::LoopRates rates;
  sim::IntegratorConfig integrator;
  WindConfig wind;
  sim::GroundConfig ground;
  InitialState initial;
  std::vector<CommandStep> commands;
  TargetConfig target;
  render::CameraConfig camera;   // the strapdown camera (mount, intrinsics, rate, latency)
  render::SensorConfig sensor;   // oracle or rendered + detector; gimbal conversion mode
  render::SceneConfig scene;     // what the renderer draws besides the target
  PolicyConfig policy;           // the onboard policy (type none: scripted commands)
  TerminationConfig termination;
  RlConfig rl;                   // what the RL environments observe, do and earn (rl_config.hpp)
  DatasetConfig dataset;         // how `interceptsim dataset` samples frames (dataset_config.hpp)

  // Everything but vehicle/controller, which LoadScenario handles itself.
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("name", &name);
    a->Visit("description", &description);
    a->Ignore("vehicle");
    a->Ignore("controller");
    a->Visit("duration_s", &duration_s, Bounds{0.0, 1e6, true, false});
    a->Visit("rates", &rates);
    a->Visit("integrator", &integrator);
    a->Visit("wind", &wind);
    a->Visit("ground", &ground);
    a->Visit("initial", &initial);
    a->Visit("commands", &commands);
    a->Visit("target", &target);
    a->Visit("camera", &camera);
    a->Visit("sensor", &sensor);
    a->Visit("scene", &scene);
    a->Visit("policy", &policy);
    a->Visit("termination", &termination);
    a->Visit("rl", &rl);
    a->Visit("dataset", &dataset);
    a->Ignore("campaign");  // Monte-Carlo settings: read by LoadCampaign
  }

  sim::RunConfig MakeRunConfig() const;
  sim::PlantState MakeInitialState() const;
};

// Reads and validates every section of a scenario document but `campaign:` (commands load a
// file with LoadScenarioFile, scenario_file.hpp, which validates that too); `path` names it in
// errors and anchors relative paths. `vehicle:` may name a file (relative to the scenario's
// folder, then to the data folder's scenarios/, isim/base/data_dir.hpp) or hold the vehicle
// inline. Throws InputError.
Scenario LoadScenarioFromNode(const YAML::Node& root, const std::string& path);

// The checks across fields that follow reading (command times, thrust limits, camera, scene,
// whole-hertz camera rate, a vehicle that can lift itself); `root`, when given, locates errors
// in the file. Throws InputError.
void ValidateScenario(const Scenario& s, const YAML::Node& root = YAML::Node());

// Replaces the scenario's policy with the one in `file` (fly and batch --policy): a JSON policy
// file (the method's or an RL fine-tuning's export) flies as paper_nn, its other params kept when
// the scenario's policy is paper_nn already; a .pt file as torchscript; a .so file as plugin. The
// file is made absolute, so the resolved scenario replays it from anywhere. Throws InputError
// naming `option` when the scenario has no policy, the file's kind is none of these, or the
// scenario is then invalid (e.g. the file is missing).
void OverridePolicy(Scenario* s, const std::string& file, const std::string& option = "--policy");

// The scenario with every default written out and the vehicle inline; LoadScenario reads it
// back to the same Scenario.
std::string ResolvedScenarioYaml(const Scenario& s);

}  // namespace isim::scenarios
