// Built-in policies on hand-checked observations: sign conventions of the paper's frames.
#include <cmath>

#include <gtest/gtest.h>

#include "isim/base/errors.hpp"
#include "isim/policy/builtin.hpp"
#include "isim/policy/method/policy_file.hpp"

namespace isim::policy {
namespace {

const std::string kNet = std::string(ISIM_SOURCE_DIR) + "/policy/networks/paper_ibvs.json";

Observation Obs(double px, double py, double speed = 15.0, double cz = 10.0) {
  Observation o;
  o.t_s = 2.0;
  o.target_valid = true;
  o.focal_px = 640;
  o.p_bar = {px, py};
  o.p_px = o.p_bar * o.focal_px;
  o.forward_speed_cmd_mps = speed;
  o.c_z_m = cz;
  o.c_z_source = DistanceSource::kFixed;
  return o;
}

std::vector<std::unique_ptr<Policy>> All() {
  std::vector<std::unique_ptr<Policy>> v;
  v.push_back(MakePaperNnPolicy(PaperNnParams{}, ISIM_SOURCE_DIR));
  v.push_back(MakeIbvsPolicy(IbvsParams{}));
  v.push_back(MakePnPolicy(PnParams{}));
  v.push_back(MakePursuitPolicy(PursuitParams{}));
  return v;
}

TEST(Frames, GimbalAxesInNed) {
  // Heading north: gimbal z = north, x = east, y = down.
  EXPECT_TRUE(GimbalToNed(0.0, {0, 0, 1}).isApprox(Eigen::Vector3d(1, 0, 0)));
  EXPECT_TRUE(GimbalToNed(0.0, {1, 0, 0}).isApprox(Eigen::Vector3d(0, 1, 0)));
  EXPECT_TRUE(GimbalToNed(0.0, {0, 1, 0}).isApprox(Eigen::Vector3d(0, 0, 1)));
  // Heading east: forward is east, right is south.
  EXPECT_TRUE(GimbalToNed(M_PI / 2, {0, 0, 1}).isApprox(Eigen::Vector3d(0, 1, 0), 1e-12));
  EXPECT_TRUE(GimbalToNed(M_PI / 2, {1, 0, 0}).isApprox(Eigen::Vector3d(-1, 0, 0), 1e-12));
  const Eigen::Vector3d v(1, -2, 3);
  EXPECT_TRUE(NedToGimbal(0.7, GimbalToNed(0.7, v)).isApprox(v, 1e-12));
}

TEST(BuiltinPolicies, CentredTargetGivesNoLateralCommand) {
  for (auto& p : All()) {
    p->Reset(1);
    const Action a = p->Act(Obs(0, 0));
    if (p->name() == "paper_nn") {
      // The network is trained, not exact: near-zero lateral command at the centre.
      EXPECT_LT(a.v_G_mps.head<2>().norm(), 0.5) << p->name();
    } else {
      EXPECT_NEAR(a.v_G_mps.x(), 0.0, 1e-12) << p->name();
      EXPECT_NEAR(a.v_G_mps.y(), 0.0, 1e-12) << p->name();
    }
    EXPECT_NEAR(a.v_G_mps.z(), 15.0, 1e-9) << p->name();
    EXPECT_EQ(a.yaw_rate_radps, 0.0) << p->name();
  }
}

TEST(BuiltinPolicies, TargetRightMovesAndYawsRightTargetLowMovesDown) {
  for (auto& p : All()) {
    p->Reset(1);
    const Action right = p->Act(Obs(0.3, 0));
    EXPECT_GT(right.v_G_mps.x(), 0.2) << p->name();      // gimbal x is right
    EXPECT_GT(right.yaw_rate_radps, 0.0) << p->name();   // about the down axis: turn right
    p->Reset(1);
    const Action low = p->Act(Obs(0, 0.3));
    EXPECT_GT(low.v_G_mps.y(), 0.2) << p->name();        // gimbal y is down
    p->Reset(1);
    const Action left_up = p->Act(Obs(-0.3, -0.3));
    EXPECT_LT(left_up.v_G_mps.x(), -0.2) << p->name();
    EXPECT_LT(left_up.v_G_mps.y(), -0.2) << p->name();
  }
}

TEST(PaperNn, ReproducesTheNetworkAndTheYawLaw) {
  PaperNnParams params;
  auto p = MakePaperNnPolicy(params, ISIM_SOURCE_DIR);
  method::IbvsNetworkPolicy net(method::LoadPolicyFile(kNet));
  for (double px : {-0.8, -0.1, 0.0, 0.35})
    for (double py : {-0.5, 0.2, 0.9})
      for (double cz : {1.0, 10.0, 40.0}) {
        const Observation o = Obs(px, py, 12.0, cz);
        const Action a = p->Act(o);
        const Eigen::Vector2d expected = net.Command(px, py, 12.0, cz);
        EXPECT_EQ(a.v_G_mps.x(), expected.x());
        EXPECT_EQ(a.v_G_mps.y(), expected.y());
        EXPECT_EQ(a.v_G_mps.z(), 12.0);
        EXPECT_DOUBLE_EQ(a.yaw_rate_radps, 0.002 * px * 640);
      }
  // Inputs outside the trained region are clamped (v_z = 0 at the start of the ramp).
  const Action a = p->Act(Obs(0.2, 0.1, 0.0, 10.0));
  const Eigen::Vector2d expected = net.Command(0.2, 0.1, 0.1, 10.0);
  EXPECT_EQ(a.v_G_mps.x(), expected.x());
  EXPECT_EQ(a.v_G_mps.z(), 0.0);
}

TEST(PaperNn, NeedsADistanceEstimate) {
  auto p = MakePaperNnPolicy(PaperNnParams{}, ISIM_SOURCE_DIR);
  EXPECT_THROW(p->Act(Obs(0.1, 0.1, 15, std::nan(""))), std::runtime_error);
}

// A policy file name longer than the file system allows is a missing file (InputError), not a
// std::filesystem_error (the scenario fuzz target found the same in the vehicle file lookup).
TEST(PaperNn, OverlongPolicyFileNameIsAnInputError) {
  PaperNnParams params;
  params.policy_file = "networks/" + std::string(300, 'a') + ".json";
  EXPECT_THROW(MakePaperNnPolicy(params, ISIM_SOURCE_DIR), InputError);
}

TEST(Ibvs, MatchesTheReducedInteractionMatrixLaw) {
  // With the law's command, ė = L_s' v must equal -λ e (up to the lateral clip).
  IbvsParams prm;
  prm.adaptive = false;
  prm.lambda = 1.5;
  auto p = MakeIbvsPolicy(prm);
  const Observation o = Obs(0.1, -0.05, 15.0, 20.0);
  const Action a = p->Act(o);
  const double px = o.p_bar.x(), py = o.p_bar.y(), cz = o.c_z_m;
  Eigen::Matrix<double, 2, 4> L;
  L << -1 / cz, 0, px / cz, -(1 + px * px),
       0, -1 / cz, py / cz, -px * py;
  const Eigen::Vector4d v(a.v_G_mps.x(), a.v_G_mps.y(), a.v_G_mps.z(), a.yaw_rate_radps);
  EXPECT_TRUE((L * v).isApprox(-1.5 * o.p_bar, 1e-12));
}

TEST(Ibvs, AdaptiveGainIsViSPLike) {
  IbvsParams prm;
  EXPECT_DOUBLE_EQ(AdaptiveGain(prm, 0.0), prm.lambda_0);
  EXPECT_NEAR(AdaptiveGain(prm, 1e3), prm.lambda_inf, 1e-12);
  // Slope at zero is -lambda_slope_0.
  const double h = 1e-7;
  EXPECT_NEAR((AdaptiveGain(prm, h) - AdaptiveGain(prm, 0)) / h, -prm.lambda_slope_0, 1e-3);
}

TEST(Pn, TurnsTowardsAMovingLineOfSight) {
  auto p = MakePnPolicy(PnParams{});
  p->Reset(1);
  Observation o = Obs(0, 0);
  p->Act(o);
  // The line of sight drifts right: PN turns the flight direction right (more than pursuit).
  o.t_s += 1.0 / 30;
  o.p_bar = {0.02, 0};
  o.p_px = o.p_bar * 640;
  const Action a = p->Act(o);
  EXPECT_GT(a.v_G_mps.x(), 0.0);
  EXPECT_NEAR(a.v_G_mps.norm(), 15.0, 1e-9);
}

TEST(Pursuit, FliesAlongTheLineOfSight) {
  auto p = MakePursuitPolicy(PursuitParams{});
  const Action a = p->Act(Obs(0.2, -0.1, 10.0));
  EXPECT_TRUE(a.v_G_mps.isApprox(Eigen::Vector3d(0.2, -0.1, 1).normalized() * 10.0, 1e-12));
}

}  // namespace
}  // namespace isim::policy
