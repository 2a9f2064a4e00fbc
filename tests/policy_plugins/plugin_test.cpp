// Shared-library policy plug-ins: the example plug-in's actions and the loader's errors.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <string>

#include "isim/policy/plugin_policy.hpp"
#include "isim/base/errors.hpp"
#include "../support/message_of.hpp"
#include "numbered_observation.hpp"

namespace isim::policy {
namespace {

// A valid detection at normalised p̄ (pixels = p̄ * 640), commanded forward speed 10 m/s.
Observation Seen(double pbx, double pby) {
  Observation o;
  o.target_valid = true;
  o.target_age_s = 0.01;
  o.p_bar = Eigen::Vector2d(pbx, pby);
  o.p_px = o.p_bar * o.focal_px;
  o.forward_speed_cmd_mps = 10.0;
  return o;
}

std::unique_ptr<Policy> Example(const std::string& config = "") {
  return MakePluginPolicy({ISIM_EXAMPLE_PLUGIN, config}, "");
}

using isim::testing::MessageOf;

TEST(ExamplePlugin, CentredTargetGivesZeroLateral) {
  const Action a = Example()->Act(Seen(0, 0));
  EXPECT_EQ(a.v_G_mps, Eigen::Vector3d(0, 0, 10));
  EXPECT_EQ(a.yaw_rate_radps, 0.0);
}

TEST(ExamplePlugin, TargetRightMovesAndTurnsRight) {
  const Action a = Example()->Act(Seen(0.2, 0));
  const double n = std::sqrt(1.0 + 0.04);
  EXPECT_GT(a.v_G_mps.x(), 0.0);
  EXPECT_NEAR(a.v_G_mps.x(), 10 * 0.2 / n, 1e-12);
  EXPECT_NEAR(a.v_G_mps.y(), 0.0, 1e-12);
  EXPECT_NEAR(a.v_G_mps.z(), 10 / n, 1e-12);
  EXPECT_NEAR(a.v_G_mps.norm(), 10.0, 1e-12);  // pursuit at the commanded speed
  EXPECT_NEAR(a.yaw_rate_radps, 0.002 * 128.0, 1e-12);  // ω_y = k p_x, default k
}

TEST(ExamplePlugin, TargetBelowLeftMovesDownLeftAndTurnsLeft) {
  const Action a = Example()->Act(Seen(-0.1, 0.3));
  EXPECT_LT(a.v_G_mps.x(), 0.0);
  EXPECT_GT(a.v_G_mps.y(), 0.0);  // gimbal y is down
  EXPECT_NEAR(a.v_G_mps.y() / a.v_G_mps.z(), 0.3, 1e-12);  // along the line of sight
  EXPECT_NEAR(a.yaw_rate_radps, 0.002 * -64.0, 1e-12);
}

TEST(ExamplePlugin, ConfigSetsYawGain) {
  const Action a = Example("k=0.01")->Act(Seen(0.1, 0));
  EXPECT_NEAR(a.yaw_rate_radps, 0.01 * 64.0, 1e-12);
}

TEST(ExamplePlugin, LostTargetHoldsZeroLateralAndNoTurn) {
  Observation o = Seen(0.3, -0.2);
  o.target_valid = false;
  const Action a = Example()->Act(o);
  EXPECT_EQ(a.v_G_mps, Eigen::Vector3d(0, 0, 10));
  EXPECT_EQ(a.yaw_rate_radps, 0.0);
}

TEST(ExamplePlugin, BadConfigIsInputErrorWithPluginMessage) {
  const std::string msg = MessageOf<InputError>([] { Example("k=abc"); });
  EXPECT_NE(msg.find(ISIM_EXAMPLE_PLUGIN), std::string::npos) << msg;
  EXPECT_NE(msg.find("config k: 'abc' is not a number"), std::string::npos) << msg;
}

TEST(ExamplePlugin, ErrorCodeBecomesRuntimeErrorWithItsMessage) {
  auto p = Example("throw=3");
  p->Act(Seen(0, 0));
  p->Act(Seen(0, 0));
  const std::string msg = MessageOf<std::runtime_error>([&] { p->Act(Seen(0, 0)); });
  EXPECT_NE(msg.find("failing on call 3 as configured"), std::string::npos) << msg;
  EXPECT_NE(msg.find(ISIM_EXAMPLE_PLUGIN), std::string::npos) << msg;
}

TEST(ExamplePlugin, ResetRecreatesTheInstance) {
  auto p = Example("throw=2");
  p->Act(Seen(0, 0));
  p->Reset(7);  // a new instance: its call counter starts again
  EXPECT_NO_THROW(p->Act(Seen(0, 0)));
  EXPECT_THROW(p->Act(Seen(0, 0)), std::runtime_error);
}

TEST(ExamplePlugin, NameIsTheFile) {
  EXPECT_EQ(Example()->name(),
            "plugin:" + std::filesystem::path(ISIM_EXAMPLE_PLUGIN).filename().string());
}

TEST(PluginLoader, RelativePathResolvesAgainstBaseDir) {
  const std::filesystem::path so(ISIM_EXAMPLE_PLUGIN);
  auto p = MakePluginPolicy({so.filename().string(), ""}, so.parent_path().string());
  EXPECT_EQ(p->Act(Seen(0, 0)).v_G_mps, Eigen::Vector3d(0, 0, 10));
}

TEST(PluginLoader, MissingFileIsInputErrorNamingIt) {
  const std::string msg =
      MessageOf<InputError>([] { MakePluginPolicy({"no_such_plugin.so", ""}, "/nowhere"); });
  EXPECT_NE(msg.find("/nowhere/no_such_plugin.so"), std::string::npos) << msg;
  EXPECT_NE(msg.find("file not found"), std::string::npos) << msg;
}

TEST(PluginLoader, EmptyPathIsInputError) {
  EXPECT_THROW(MakePluginPolicy({"", ""}, ""), InputError);
}

TEST(PluginLoader, NotASharedObjectIsDlopenErrorNamingIt) {
  const std::string file = ::testing::TempDir() + "isim_not_a_plugin.so";
  std::ofstream(file) << "not an ELF file\n";
  const std::string msg = MessageOf<InputError>([&] { MakePluginPolicy({file, ""}, ""); });
  EXPECT_NE(msg.find(file), std::string::npos) << msg;
  EXPECT_NE(msg.find("dlopen failed"), std::string::npos) << msg;
  std::filesystem::remove(file);
}

TEST(PluginLoader, MissingSymbolIsNamed) {
  const std::string msg =
      MessageOf<InputError>([] { MakePluginPolicy({ISIM_MISSING_ACT_PLUGIN, ""}, ""); });
  EXPECT_NE(msg.find(ISIM_MISSING_ACT_PLUGIN), std::string::npos) << msg;
  EXPECT_NE(msg.find("missing symbol 'isim_policy_act'"), std::string::npos) << msg;
}

TEST(PluginLoader, AbiMismatchNamesBothVersions) {
  const std::string msg =
      MessageOf<InputError>([] { MakePluginPolicy({ISIM_WRONG_VERSION_PLUGIN, ""}, ""); });
  EXPECT_NE(msg.find(ISIM_WRONG_VERSION_PLUGIN), std::string::npos) << msg;
  EXPECT_NE(msg.find("ABI version mismatch"), std::string::npos) << msg;
  EXPECT_NE(msg.find("version 42"), std::string::npos) << msg;
  EXPECT_NE(msg.find("version " + std::to_string(ISIM_POLICY_ABI_VERSION)), std::string::npos)
      << msg;
}

TEST(PluginLoader, CxxExceptionBecomesRuntimeErrorWithItsMessage) {
  auto p = MakePluginPolicy({ISIM_PROBE_PLUGIN, ""}, "");
  Observation o;
  o.t_s = -1;
  const std::string msg = MessageOf<std::runtime_error>([&] { p->Act(o); });
  EXPECT_NE(msg.find("probe plug-in: negative time"), std::string::npos) << msg;
  EXPECT_NE(msg.find(ISIM_PROBE_PLUGIN), std::string::npos) << msg;
}

TEST(PluginLoader, ResetPassesTheSeed) {
  auto p = MakePluginPolicy({ISIM_PROBE_PLUGIN, ""}, "");
  EXPECT_EQ(p->Act(Observation{}).v_G_mps.x(), 0.0);  // created with seed 0
  p->Reset(12345);
  EXPECT_EQ(p->Act(Observation{}).v_G_mps.x(), 12345.0);
}

TEST(PluginLoader, ObservationReachesThePlugin) {
  auto p = MakePluginPolicy({ISIM_PROBE_PLUGIN, ""}, "");
  Observation o = Seen(0, 0);
  o.t_s = 2.5;
  o.c_z_source = DistanceSource::kBoxSize;
  const Action a = p->Act(o);
  EXPECT_EQ(a.v_G_mps, Eigen::Vector3d(0, 3, 1));
  EXPECT_EQ(a.yaw_rate_radps, 2.5);
}

TEST(PluginAbi, CMirrorHoldsEveryField) {
  const Observation o = testing::NumberedObservation(DistanceSource::kFixed);
  ASSERT_TRUE(std::isinf(o.target_age_s));
  const isim_observation c = ToC(o);
  EXPECT_EQ(c.t_s, 1);
  EXPECT_EQ(c.target_valid, 1);
  EXPECT_TRUE(std::isinf(c.target_age_s));
  EXPECT_EQ(c.p_bar[0], 2);
  EXPECT_EQ(c.p_bar[1], 3);
  EXPECT_EQ(c.p_px[0], 4);
  EXPECT_EQ(c.p_px[1], 5);
  EXPECT_EQ(c.box_size_px[0], 6);
  EXPECT_EQ(c.box_size_px[1], 7);
  EXPECT_EQ(c.focal_px, 8);
  EXPECT_EQ(c.q_WB[0], 9);
  EXPECT_EQ(c.q_WB[1], 10);
  EXPECT_EQ(c.q_WB[2], 11);
  EXPECT_EQ(c.q_WB[3], 12);
  EXPECT_EQ(c.yaw_rad, 13);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(c.v_W_mps[i], 14 + i);
    EXPECT_EQ(c.v_G_mps[i], 17 + i);
    EXPECT_EQ(c.w_B_radps[i], 20 + i);
  }
  EXPECT_EQ(c.forward_speed_cmd_mps, 23);
  EXPECT_TRUE(std::isnan(c.c_z_m));
  EXPECT_EQ(c.c_z_source, ISIM_CZ_SOURCE_FIXED);
  isim_action ca{{1, 2, 3}, 4};
  const Action a = FromC(ca);
  EXPECT_EQ(a.v_G_mps, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(a.yaw_rate_radps, 4);
}

TEST(ExamplePlugin, NonFiniteActionIsRuntimeError) {
  Observation o = Seen(0, 0);
  o.p_px.x() = std::numeric_limits<double>::quiet_NaN();  // yaw rate k p_x becomes NaN
  const std::string msg = MessageOf<std::runtime_error>([&] { Example()->Act(o); });
  EXPECT_NE(msg.find("non-finite"), std::string::npos) << msg;
}

}  // namespace
}  // namespace isim::policy
