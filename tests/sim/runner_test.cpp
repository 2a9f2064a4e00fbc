// The multi-rate closed loop: scheduling, determinism, ground handling, CVODE vs RK4.
#include <cmath>

#include <gtest/gtest.h>

#include "isim/sim/runner.hpp"
#include "isim/sim/scripted_commands.hpp"

namespace isim::sim {
namespace {

class Recorder final : public TrajectorySink {
 public:
  void Append(const TrajectorySample& s) override { samples.push_back(s); }
  std::vector<TrajectorySample> samples;
};

// Counts its ticks, to check the scheduler.
class CountingObserver final : public RunObserver {
 public:
  explicit CountingObserver(int hz) : hz_(hz) {}
  int rate_hz() const override { return hz_; }
  std::optional<Termination> Tick(const TickContext& ctx) override {
    times.push_back(ctx.t_s);
    return std::nullopt;
  }
  std::vector<double> times;

 private:
  int hz_;
};

control::Px4Params PaperPx4() {
  control::Px4Params p;
  p.MPC_THR_HOVER = 0.2345;
  p.MPC_XY_VEL_MAX = 20;
  return p;
}

TEST(Runner, BaseRateIsLeastCommonMultiple) {
  LoopRates r;  // 100, 200, 800, 30, 100
  CountingObserver cam(10);
  EXPECT_EQ(BaseRateHz(r, {&cam}), 2400);
}

TEST(Runner, ObserversTickAtTheirRate) {
  const VehicleParams v;
  RunConfig cfg;
  cfg.duration_s = 1.0;
  CountingObserver cam(10);
  ScriptedCommands cmd({});
  RunClosedLoop(v, PaperPx4(), cfg, HoverState(v, {0, 0, -10}, 0), &cmd, {&cam}, nullptr);
  ASSERT_EQ(cam.times.size(), 11u);  // t = 0, 0.1, ..., 1.0
  for (std::size_t i = 0; i < cam.times.size(); ++i) EXPECT_DOUBLE_EQ(cam.times[i], i * 0.1);
}

TEST(Runner, HoverHoldsStill) {
  const VehicleParams v;
  RunConfig cfg;
  cfg.duration_s = 5.0;
  ScriptedCommands cmd({});
  const RunResult r = RunClosedLoop(v, PaperPx4(), cfg, HoverState(v, {0, 0, -10}, 0.5), &cmd, {}, nullptr);
  EXPECT_EQ(r.termination, "completed");
  EXPECT_LT((r.final_state.p_W_m - Eigen::Vector3d(0, 0, -10)).norm(), 0.05);
  EXPECT_LT(r.max_tilt_rad, 1e-3);
}

// The 5 s aggressive closed-loop manoeuvre flown with both integrators.
std::vector<TrajectorySample> Aggressive(const std::string& integrator) {
  const VehicleParams v;
  RunConfig cfg;
  cfg.duration_s = 5.0;
  cfg.integrator.type = integrator;
  cfg.integrator.rk4_step_s = 0.001;
  ScriptedCommands cmd({{0.0, {10, 0, 0}, 1.0}, {1.5, {-5, 8, -2}, -1.5}, {3.0, {0, -10, 1}, 2.0}});
  Recorder rec;
  const RunResult r = RunClosedLoop(v, PaperPx4(), cfg, HoverState(v, {0, 0, -30}, 0), &cmd, {}, &rec);
  EXPECT_EQ(r.termination, "completed") << r.message;
  return rec.samples;
}

TEST(Runner, CvodeAndRk4AgreeInClosedLoop) {
  const auto a = Aggressive("cvode"), b = Aggressive("rk4");
  ASSERT_EQ(a.size(), b.size());
  double max_tilt = 0, max_dp = 0, max_dq = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    max_tilt = std::max(max_tilt, TiltAngle(a[i].state.q_WB));
    max_dp = std::max(max_dp, (a[i].state.p_W_m - b[i].state.p_W_m).norm());
    max_dq = std::max(max_dq, a[i].state.q_WB.angularDistance(b[i].state.q_WB));
  }
  EXPECT_GT(max_tilt, 20 * M_PI / 180);  // it really is aggressive
  EXPECT_LT(max_dp, 1e-3);
  EXPECT_LT(max_dq, 1e-4);
}

TEST(Runner, RepeatedRunsAreBitIdentical) {
  const auto a = Aggressive("cvode"), b = Aggressive("cvode");
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].state.p_W_m, b[i].state.p_W_m);
    EXPECT_EQ(a[i].u, b[i].u);
  }
}

TEST(Runner, FastGroundContactIsACrash) {
  const VehicleParams v;
  RunConfig cfg;
  cfg.duration_s = 10.0;
  PlantState x0 = HoverState(v, {0, 0, -20}, 0);
  x0.rotor.fill(0.0);
  // Rotors commanded off: a free fall from 20 m reaches ~19.8 m/s.
  class Off final : public CommandSource {
   public:
    control::OffboardSetpoint Command(const TickContext&, std::optional<Termination>*) override {
      control::OffboardSetpoint sp;
      sp.v_W_mps = {0, 0, 40};  // dive (clamped to MPC_Z_VEL_MAX_DN by the controller)
      return sp;
    }
  } dive;
  control::Px4Params px4 = PaperPx4();
  px4.MPC_Z_VEL_MAX_DN = 10;
  const RunResult r = RunClosedLoop(v, px4, cfg, x0, &dive, {}, nullptr);
  EXPECT_EQ(r.termination, "ground_crash") << r.message;
  EXPECT_NEAR(r.final_state.p_W_m.z(), 0.0, 1e-3);
  EXPECT_LT(r.t_end_s, 10.0);
}

TEST(Runner, SlowDescentLandsAndStays) {
  const VehicleParams v;
  RunConfig cfg;
  cfg.duration_s = 12.0;
  ScriptedCommands cmd({{0.0, {0, 0, 1.0}, 0.0}});  // descend at 1 m/s from 5 m
  Recorder rec;
  const RunResult r = RunClosedLoop(v, PaperPx4(), cfg, HoverState(v, {0, 0, -5}, 0), &cmd, {}, &rec);
  EXPECT_EQ(r.termination, "completed") << r.message;
  EXPECT_TRUE(rec.samples.back().landed);
  for (const auto& s : rec.samples) EXPECT_LE(s.state.p_W_m.z(), 1e-9);  // never below ground
}

}  // namespace
}  // namespace isim::sim
