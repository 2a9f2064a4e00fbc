// Scenario loading: shipped files, overrides, validation, resolved round trip.
#include <algorithm>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "isim/base/format.hpp"
#include "isim/base/yaml_archive.hpp"
#include "isim/scenarios/campaign_spec.hpp"
#include "isim/scenarios/scenario.hpp"
#include "isim/base/errors.hpp"
#include "isim/scenarios/scenario_file.hpp"

namespace isim::scenarios {
namespace {

const std::string kData = ISIM_TEST_DATA;
const std::string kShipped = std::string(ISIM_SOURCE_DIR) + "/scenarios/";

std::string ErrorOf(const std::string& path) {
  try {
    LoadScenario(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Scenario, ShippedVelocityStepLoadsWithPaperVehicle) {
  const Scenario s = LoadScenario(kShipped + "velocity_step.yaml");
  EXPECT_EQ(s.name, "velocity_step");
  EXPECT_DOUBLE_EQ(s.vehicle.params.mass_kg, 1.1);
  EXPECT_DOUBLE_EQ(s.vehicle.params.inertia_kgm2.y(), 0.0089);
  EXPECT_DOUBLE_EQ(s.vehicle.params.rotor_time_constant_s, 0.03);
  EXPECT_DOUBLE_EQ(s.vehicle.px4.MPC_THR_HOVER, 0.2345);
  EXPECT_DOUBLE_EQ(s.vehicle.px4.MPC_XY_VEL_P_ACC, 2.5);  // re-tuned in the vehicle file
  EXPECT_DOUBLE_EQ(s.vehicle.px4.MPC_Z_VEL_P_ACC, 4.0);   // PX4 default kept
  EXPECT_EQ(s.commands.size(), 4u);
}

TEST(Scenario, ControllerOverridesApplyOnTopOfVehicleFile) {
  const Scenario s = LoadScenario(kData + "/controller_override.yaml");
  EXPECT_DOUBLE_EQ(s.vehicle.px4.MPC_XY_VEL_P_ACC, 2.5);
  EXPECT_DOUBLE_EQ(s.vehicle.px4.MPC_XY_VEL_MAX, 20.0);  // from the vehicle file
}

TEST(Scenario, ResolvedFileReloadsToTheSameScenario) {
  const Scenario s = LoadScenario(kShipped + "velocity_step.yaml");
  const std::string text = ResolvedScenarioYaml(s);
  const std::string path = ::testing::TempDir() + "/resolved.yaml";
  {
    std::ofstream f(path);
    f << text;
  }
  const Scenario back = LoadScenario(path);
  const std::string again = ResolvedScenarioYaml(back);
  // Only the provenance comment differs (the vehicle is inline now).
  EXPECT_EQ(text.substr(text.find('\n')), again.substr(again.find('\n')));
  EXPECT_NE(text.find("MC_YAW_WEIGHT"), std::string::npos);  // defaults written out
  EXPECT_NE(text.find("rk4_substeps"), std::string::npos);
}

TEST(Scenario, BadFilesNameTheProblem) {
  EXPECT_NE(ErrorOf(kData + "/bad_syntax.yaml").find("bad_syntax.yaml:4"), std::string::npos)
      << ErrorOf(kData + "/bad_syntax.yaml");
  EXPECT_NE(ErrorOf(kData + "/unknown_key.yaml").find("'initial.velocty_ned_mps': unknown key"), std::string::npos)
      << ErrorOf(kData + "/unknown_key.yaml");
  EXPECT_NE(ErrorOf(kData + "/wrong_type.yaml").find("'duration_s': expected a number"), std::string::npos);
  EXPECT_NE(ErrorOf(kData + "/negative_mass.yaml").find("'vehicle.mass_kg'"), std::string::npos)
      << ErrorOf(kData + "/negative_mass.yaml");
  // A missing vehicle file: the scenario's file:line, the key, and every place looked at.
  const std::string vehicle = ErrorOf(kData + "/missing_vehicle.yaml");
  EXPECT_NE(vehicle.find("missing_vehicle.yaml:2:"), std::string::npos) << vehicle;
  EXPECT_NE(vehicle.find("key 'vehicle': vehicle file 'vehicles/no_such_quad.yaml' not found (looked for "),
            std::string::npos) << vehicle;
  EXPECT_NE(vehicle.find("tests/scenarios/data/vehicles/no_such_quad.yaml, "), std::string::npos) << vehicle;
  EXPECT_NE(vehicle.find("scenarios/vehicles/no_such_quad.yaml)"), std::string::npos) << vehicle;
  EXPECT_NE(ErrorOf(kData + "/nope.yaml").find("nope.yaml: file not found"), std::string::npos);
}

TEST(Scenario, BadCameraEffectsNameTheKey) {
  EXPECT_NE(ErrorOf(kData + "/effects_unknown_key.yaml").find("'sensor.effects.motion_blur.exposre_s': unknown key"),
            std::string::npos)
      << ErrorOf(kData + "/effects_unknown_key.yaml");
  EXPECT_NE(ErrorOf(kData + "/effects_out_of_range.yaml").find("'sensor.effects.rolling_shutter.bands'"),
            std::string::npos)
      << ErrorOf(kData + "/effects_out_of_range.yaml");
  // Longer than the 30 Hz frame period.
  EXPECT_NE(ErrorOf(kData + "/effects_exposure_too_long.yaml").find("sensor.effects.motion_blur.exposure_s"),
            std::string::npos)
      << ErrorOf(kData + "/effects_exposure_too_long.yaml");
}

}  // namespace
}  // namespace isim::scenarios

namespace isim::scenarios {
namespace {

// A run's scenario sets the sampled values straight into the fields; it must be exactly the
// scenario a YAML round trip of the resolved scenario with the values' exact text gives (the
// way the campaign's paths are defined).
TEST(Campaign, RunScenarioEqualsTheResolvedYamlWithTheSampledValues) {
  for (const std::string name : {"paper_balloon_15ms", "offset_sweep", "latency_sweep", "moving_target", "wind_gusts"}) {
    const std::string path = std::string(ISIM_SOURCE_DIR) + "/scenarios/" + name + ".yaml";
    const YAML::Node root = LoadYamlNode(path);
    const Scenario base = LoadScenarioFromNode(root, path);
    const CampaignSpec c = LoadCampaign(root, path, base);
    ASSERT_FALSE(c.vary.empty()) << name;
    for (int i = 0; i < std::min(c.total_runs(), 25); ++i) {
      const RunSpec r = PlanRun(c, i);
      YAML::Node doc = YAML::Load(ResolvedScenarioYaml(base));
      for (std::size_t k = 0; k < c.vary.size(); ++k) {
        // Walk the dotted path with [i] indices and write the exact text.
        YAML::Node cur;
        cur.reset(doc);
        std::stringstream ss(c.vary[k].path);
        std::string part;
        while (std::getline(ss, part, '.')) {
          const auto lb = part.find('[');
          YAML::Node next = cur[part.substr(0, lb)];
          cur.reset(next);
          if (lb != std::string::npos) {
            YAML::Node el = cur[std::stoi(part.substr(lb + 1))];
            cur.reset(el);
          }
        }
        cur = ExactNumber(r.values[k]);
      }
      const Scenario via_yaml = LoadScenarioFromNode(doc, path);
      // All but the provenance comment (the YAML round trip has the vehicle inline).
      const std::string direct = ResolvedScenarioYaml(ScenarioForRun(base, c, r));
      const std::string yaml = ResolvedScenarioYaml(via_yaml);
      EXPECT_TRUE(direct.substr(direct.find('\n')) == yaml.substr(yaml.find('\n'))) << name << " run " << i;
    }
  }
}

// A sampled value outside its field's range is the run's error, naming the field.
TEST(Campaign, SampledValueOutOfRangeNamesTheField) {
  const std::string path = std::string(ISIM_SOURCE_DIR) + "/scenarios/paper_balloon_15ms.yaml";
  const YAML::Node root = LoadYamlNode(path);
  const Scenario base = LoadScenarioFromNode(root, path);
  CampaignSpec c;
  c.vary = {{"vehicle.mass_kg", "choice", {-1.0}}, {"rates.log_hz", "choice", {2.5}}};
  try {
    ScenarioForRun(base, c, PlanRun(c, 3));
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("run 3: sampled values make the scenario invalid"), std::string::npos) << m;
    EXPECT_NE(m.find("key 'vehicle.mass_kg': value -1 is out of range (0, inf]"), std::string::npos) << m;
  }
  c.vary = {{"rates.log_hz", "choice", {2.5}}};
  try {
    ScenarioForRun(base, c, PlanRun(c, 0));
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("key 'rates.log_hz': expected an integer, got '2.5'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace isim::scenarios
