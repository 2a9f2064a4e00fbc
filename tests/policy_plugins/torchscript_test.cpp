// TorchScript policies: a tiny module scripted from C++ implementing the example plug-in's law
// must match the .so plug-in; the loader's and forward's errors are clear.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

#include "isim/policy/plugin_policy.hpp"
#include "isim/policy/torchscript_policy.hpp"
#include "isim/base/errors.hpp"
#include "../support/message_of.hpp"
#include "numbered_observation.hpp"
#include "tiny_modules.hpp"

namespace isim::policy {
namespace {

std::string Tmp(const std::string& name) { return ::testing::TempDir() + name; }

TorchScriptParams Params(const std::string& path, const std::string& dtype = "float64") {
  TorchScriptParams p;
  p.path = path;
  p.dtype = dtype;
  return p;
}

// A random but plausible observation; about one in five has no valid target.
Observation RandomObservation(std::mt19937_64* rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Observation o;
  o.t_s = 5.0 + 5.0 * u(*rng);
  o.target_valid = u(*rng) > -0.6;
  o.target_age_s = 0.05 + 0.05 * u(*rng);
  o.p_bar = Eigen::Vector2d(0.6 * u(*rng), 0.4 * u(*rng));
  o.p_px = o.p_bar * o.focal_px;
  o.box_size_px = Eigen::Vector2d(20 + 10 * u(*rng), 20 + 10 * u(*rng));
  o.q_WB = Eigen::Quaterniond(Eigen::Vector4d(u(*rng), u(*rng), u(*rng), 1.0).normalized());
  o.yaw_rad = 3.0 * u(*rng);
  o.v_W_mps = 10.0 * Eigen::Vector3d(u(*rng), u(*rng), u(*rng));
  o.v_G_mps = NedToGimbal(o.yaw_rad, o.v_W_mps);
  o.w_B_radps = Eigen::Vector3d(u(*rng), u(*rng), u(*rng));
  o.forward_speed_cmd_mps = 7.5 + 7.5 * u(*rng);
  return o;
}

using isim::testing::MessageOf;

TEST(ObservationVector, LayoutAndNonFiniteReplacements) {
  Observation o = testing::NumberedObservation(DistanceSource::kBoxSize);
  const std::vector<double> x = ObservationVector(o);
  ASSERT_EQ(x.size(), static_cast<size_t>(kObservationVectorSize));
  const std::vector<double> want = {1, 1, -1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12,
                                    13, 14, 15, 16, 17, 18, 19, 20, 21, 22, 23, -1, 3};
  EXPECT_EQ(x, want);  // age +inf -> -1, c_z NaN -> -1
  o.target_age_s = 0.25;
  o.c_z_m = 10;
  EXPECT_EQ(ObservationVector(o)[kObsAge], 0.25);
  EXPECT_EQ(ObservationVector(o)[kObsCz], 10);
}

TEST(TorchScriptPolicy, TinyModuleMatchesExamplePluginInFloat64) {
  const std::string pt = testing::SaveTinyPursuit(Tmp("isim_tiny_pursuit.pt"));
  auto torch_policy = MakeTorchScriptPolicy(Params(pt, "float64"), "");
  auto so_policy = MakePluginPolicy({ISIM_EXAMPLE_PLUGIN, ""}, "");
  torch_policy->Reset(3);
  so_policy->Reset(3);
  std::mt19937_64 rng(20240605);
  for (int i = 0; i < 500; ++i) {
    const Observation o = RandomObservation(&rng);
    const Action a = torch_policy->Act(o), b = so_policy->Act(o);
    ASSERT_NEAR((a.v_G_mps - b.v_G_mps).norm(), 0.0, 1e-9) << "observation " << i;
    ASSERT_NEAR(a.yaw_rate_radps, b.yaw_rate_radps, 1e-9) << "observation " << i;
  }
}

TEST(TorchScriptPolicy, TinyModuleMatchesExamplePluginInFloat32) {
  const std::string pt = testing::SaveTinyPursuit(Tmp("isim_tiny_pursuit32.pt"));
  auto torch_policy = MakeTorchScriptPolicy(Params(pt, "float32"), "");
  auto so_policy = MakePluginPolicy({ISIM_EXAMPLE_PLUGIN, ""}, "");
  std::mt19937_64 rng(7);
  for (int i = 0; i < 500; ++i) {
    const Observation o = RandomObservation(&rng);
    const Action a = torch_policy->Act(o), b = so_policy->Act(o);
    // float32: relative 1e-6 of the speed / yaw-rate scale.
    ASSERT_NEAR((a.v_G_mps - b.v_G_mps).norm(), 0.0, 1e-6 * (1 + b.v_G_mps.norm())) << i;
    ASSERT_NEAR(a.yaw_rate_radps, b.yaw_rate_radps, 1e-6 * (1 + std::abs(b.yaw_rate_radps))) << i;
  }
}

TEST(TorchScriptPolicy, HandCheckedActions) {
  const std::string pt = testing::SaveTinyPursuit(Tmp("isim_tiny_hand.pt"));
  auto p = MakeTorchScriptPolicy(Params(pt), "");
  Observation o;
  o.target_valid = true;
  o.forward_speed_cmd_mps = 10;
  Action a = p->Act(o);  // centred target: no lateral command, no turn
  EXPECT_NEAR((a.v_G_mps - Eigen::Vector3d(0, 0, 10)).norm(), 0.0, 1e-12);
  EXPECT_EQ(a.yaw_rate_radps, 0.0);
  o.p_bar = {0.2, 0};
  o.p_px = {128, 0};
  a = p->Act(o);  // target right: move right, turn right at k p_x
  EXPECT_GT(a.v_G_mps.x(), 0.0);
  EXPECT_NEAR(a.yaw_rate_radps, 0.002 * 128, 1e-12);
  EXPECT_EQ(p->name(), "torchscript:isim_tiny_hand.pt");
}

TEST(TorchScriptPolicy, ResetCallsModuleResetWithTheSeed) {
  const std::string pt = testing::SaveSeedEcho(Tmp("isim_seed_echo.pt"));
  auto p = MakeTorchScriptPolicy(Params(pt), "");
  EXPECT_EQ(p->Act(Observation{}).v_G_mps.x(), -1.0);
  p->Reset(42);
  EXPECT_EQ(p->Act(Observation{}).v_G_mps.x(), 42.0);
}

TEST(TorchScriptPolicy, WrongOutputShapeIsClearError) {
  const std::string pt = testing::SaveWrongShape(Tmp("isim_wrong_shape.pt"));
  auto p = MakeTorchScriptPolicy(Params(pt), "");
  const std::string msg = MessageOf<std::runtime_error>([&] { p->Act(Observation{}); });
  EXPECT_NE(msg.find("isim_wrong_shape.pt"), std::string::npos) << msg;
  EXPECT_NE(msg.find("shape [4] or [1, 4]"), std::string::npos) << msg;
  EXPECT_NE(msg.find("returned [3]"), std::string::npos) << msg;
}

TEST(TorchScriptPolicy, MissingFileIsInputErrorNamingIt) {
  const std::string msg = MessageOf<InputError>(
      [] { MakeTorchScriptPolicy(Params("no_such_policy.pt"), "/nowhere"); });
  EXPECT_NE(msg.find("/nowhere/no_such_policy.pt"), std::string::npos) << msg;
  EXPECT_NE(msg.find("file not found"), std::string::npos) << msg;
}

TEST(TorchScriptPolicy, NotAModuleIsInputErrorNamingIt) {
  const std::string file = Tmp("isim_not_a_module.pt");
  std::ofstream(file) << "not a zip archive\n";
  const std::string msg =
      MessageOf<InputError>([&] { MakeTorchScriptPolicy(Params(file), ""); });
  EXPECT_NE(msg.find(file), std::string::npos) << msg;
  EXPECT_NE(msg.find("torch::jit::load failed"), std::string::npos) << msg;
}

TEST(TorchScriptPolicy, BadDtypeIsInputError) {
  const std::string pt = testing::SaveTinyPursuit(Tmp("isim_tiny_dtype.pt"));
  EXPECT_THROW(MakeTorchScriptPolicy(Params(pt, "float16"), ""), InputError);
}

}  // namespace
}  // namespace isim::policy
