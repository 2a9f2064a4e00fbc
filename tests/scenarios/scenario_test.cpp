// Scenario loading: shipped files, overrides, validation, resolved round trip.
#include <fstream>

#include <gtest/gtest.h>

#include "isim/scenarios/scenario.hpp"
#include "isim/base/errors.hpp"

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
  EXPECT_NE(ErrorOf(kData + "/missing_vehicle.yaml").find("no_such_quad.yaml: file not found"), std::string::npos)
      << ErrorOf(kData + "/missing_vehicle.yaml");
  EXPECT_NE(ErrorOf(kData + "/nope.yaml").find("nope.yaml: file not found"), std::string::npos);
}

}  // namespace
}  // namespace isim::scenarios
