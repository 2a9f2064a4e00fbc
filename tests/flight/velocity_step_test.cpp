// Acceptance on the shipped velocity_step scenario: the paper's vehicle under the PX4-like
// cascade with PX4 defaults tracks hover -> 15 m/s -> yaw-rate step.
#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "isim/flight/fly.hpp"
#include "isim/scenarios/scenario_file.hpp"

namespace isim::flight {
using scenarios::LoadScenario;
using scenarios::Scenario;
namespace {

class VelocityStep : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scenario_ = new Scenario(LoadScenario(std::string(ISIM_SOURCE_DIR) + "/scenarios/velocity_step.yaml"));
    rec_ = new TrajectoryRecorder;
    result_ = new sim::RunResult(FlyScenario(*scenario_, rec_));
  }
  static void TearDownTestSuite() {
    delete scenario_;
    delete rec_;
    delete result_;
  }
  static const std::vector<sim::TrajectorySample>& S() { return rec_->samples; }
  static Scenario* scenario_;
  static TrajectoryRecorder* rec_;
  static sim::RunResult* result_;
};
Scenario* VelocityStep::scenario_ = nullptr;
TrajectoryRecorder* VelocityStep::rec_ = nullptr;
sim::RunResult* VelocityStep::result_ = nullptr;

TEST_F(VelocityStep, CompletesAndReachesFifteenMetresPerSecond) {
  ASSERT_EQ(result_->termination, sim::TerminationReason::kCompleted) << result_->message;
  // From 8 s after the step until the yaw step: forward speed 15 +- 0.3 m/s.
  double vmin = 1e9, vmax = -1e9;
  for (const auto& s : S())
    if (s.t_s >= 10.0 && s.t_s < 14.0) {
      vmin = std::min(vmin, s.state.v_W_mps.x());
      vmax = std::max(vmax, s.state.v_W_mps.x());
    }
  EXPECT_GT(vmin, 14.7);
  EXPECT_LT(vmax, 15.3);
}

TEST_F(VelocityStep, TiltNeverExceedsLimit) {
  const double limit = scenario_->vehicle.px4.MPC_TILTMAX_AIR * M_PI / 180.0;
  double max_tilt = 0;
  for (const auto& s : S()) max_tilt = std::max(max_tilt, sim::TiltAngle(s.state.q_WB));
  EXPECT_LE(max_tilt, limit + 1e-3) << "max tilt " << max_tilt * 180 / M_PI << " deg";
  EXPECT_GT(max_tilt, 10 * M_PI / 180);  // the step does tilt the vehicle
}

TEST_F(VelocityStep, AltitudeHeldWithinHalfAMetre) {
  const double d0 = scenario_->initial.position_ned_m.z();
  double worst = 0;
  for (const auto& s : S()) worst = std::max(worst, std::abs(s.state.p_W_m.z() - d0));
  EXPECT_LT(worst, 0.5);
}

TEST_F(VelocityStep, VelocityErrorSettlesWithoutSustainedOscillation) {
  // After settling (6 s after the step), every sample stays within 0.2 m/s of the setpoint,
  // on every axis, also through the yaw-rate step.
  double worst = 0, settle_time = -1;
  for (const auto& s : S()) {
    const double e = (s.state.v_W_mps - s.setpoint.v_W_mps).cwiseAbs().maxCoeff();
    if (s.t_s >= 8.0) worst = std::max(worst, e);
    if (s.t_s > 2.0 && e > 0.2) settle_time = s.t_s;
    if (s.t_s >= 14.0) break;
  }
  EXPECT_LT(worst, 0.2);
  EXPECT_LT(settle_time, 8.0) << "velocity error still above 0.2 m/s at t=" << settle_time;
}

TEST_F(VelocityStep, YawRateTracksItsStep) {
  // 30 deg/s from t = 14 s to 20 s: after a 1.5 s transient (the yaw torque low-pass and the
  // yaw-weighted attitude loop ring once), the measured yaw rate stays within 10 %.
  const double target = 30 * M_PI / 180;
  int n = 0;
  double peak = 0;
  for (std::size_t i = 1; i < S().size(); ++i) {
    const auto& s = S()[i];
    if (s.t_s > 14.0 && s.t_s < 20.0) peak = std::max(peak, s.state.w_B_radps.norm());
    if (s.t_s < 15.5 || s.t_s > 19.9) continue;
    double dyaw = s.rpy_rad.z() - S()[i - 1].rpy_rad.z();
    dyaw = std::remainder(dyaw, 2 * M_PI);
    const double rate = dyaw / (s.t_s - S()[i - 1].t_s);
    EXPECT_NEAR(rate, target, 0.1 * target) << "t=" << s.t_s;
    ++n;
  }
  EXPECT_GT(n, 400);
  EXPECT_LT(peak, 2.0 * target);  // overshoot bounded
  // And it stops again after the step ends.
  EXPECT_NEAR(S().back().state.w_B_radps.norm(), 0.0, 0.02);
}

// The default integrator (RK4) and CVODE's default tolerances within 1 mm and 1e-4 rad of the
// tight CVODE-BDF reference at every logged sample of the whole 24 s velocity_step.
TEST_F(VelocityStep, DefaultIntegratorsAgreeWithTheTightReference) {
  Scenario ref = *scenario_;
  ref.integrator = sim::IntegratorConfig::Reference();
  TrajectoryRecorder r;
  FlyScenario(ref, &r);
  Scenario cv = *scenario_;
  cv.integrator.type = "cvode";
  TrajectoryRecorder c;
  FlyScenario(cv, &c);
  ASSERT_EQ(scenario_->integrator.type, "rk4");
  for (const TrajectoryRecorder* a : {rec_, &c}) {
    ASSERT_EQ(a->samples.size(), r.samples.size());
    double dp = 0, dq = 0;
    for (std::size_t i = 0; i < r.samples.size(); ++i) {
      dp = std::max(dp, (a->samples[i].state.p_W_m - r.samples[i].state.p_W_m).norm());
      dq = std::max(dq, a->samples[i].state.q_WB.angularDistance(r.samples[i].state.q_WB));
    }
    EXPECT_LT(dp, 1e-3) << (a == rec_ ? "rk4" : "cvode");
    EXPECT_LT(dq, 1e-4) << (a == rec_ ? "rk4" : "cvode");
    ::testing::Test::RecordProperty(a == rec_ ? "rk4_max_position_error_m" : "cvode_max_position_error_m",
                                    std::to_string(dp));
  }
}

}  // namespace
}  // namespace isim::flight
