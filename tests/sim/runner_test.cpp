// The multi-rate closed loop: scheduling, determinism, ground handling, CVODE vs RK4.
#include <set>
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
  EXPECT_EQ(r.termination, sim::TerminationReason::kCompleted);
  EXPECT_LT((r.final_state.p_W_m - Eigen::Vector3d(0, 0, -10)).norm(), 0.05);
  EXPECT_LT(r.max_tilt_rad, 1e-3);
}

// The 5 s aggressive closed-loop manoeuvre.
std::vector<TrajectorySample> Aggressive(const IntegratorConfig& integrator, RunResult* result = nullptr,
                                         int log_hz = 100, const std::vector<RunObserver*>& observers = {}) {
  const VehicleParams v;
  RunConfig cfg;
  cfg.duration_s = 5.0;
  cfg.integrator = integrator;
  cfg.rates.log_hz = log_hz;
  ScriptedCommands cmd({{0.0, {10, 0, 0}, 1.0}, {1.5, {-5, 8, -2}, -1.5}, {3.0, {0, -10, 1}, 2.0}});
  Recorder rec;
  const RunResult r = RunClosedLoop(v, PaperPx4(), cfg, HoverState(v, {0, 0, -30}, 0), &cmd, observers, &rec);
  EXPECT_EQ(r.termination, sim::TerminationReason::kCompleted) << r.message;
  if (result) *result = r;
  return rec.samples;
}

IntegratorConfig Cvode() {
  IntegratorConfig c;
  c.type = "cvode";
  return c;
}

// The default RK4 and CVODE's default tolerances stay within 1 mm and 1e-4 rad of the tight
// CVODE-BDF reference at every logged sample of the closed loop.
TEST(Runner, DefaultIntegratorsAgreeWithTheReferenceInClosedLoop) {
  const auto ref = Aggressive(IntegratorConfig::Reference());
  double max_tilt = 0;
  for (const auto& s : ref) max_tilt = std::max(max_tilt, TiltAngle(s.state.q_WB));
  EXPECT_GT(max_tilt, 20 * M_PI / 180);  // it really is aggressive
  for (const IntegratorConfig& c : {IntegratorConfig(), Cvode()}) {
    const auto a = Aggressive(c);
    ASSERT_EQ(a.size(), ref.size());
    double max_dp = 0, max_dq = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
      max_dp = std::max(max_dp, (a[i].state.p_W_m - ref[i].state.p_W_m).norm());
      max_dq = std::max(max_dq, a[i].state.q_WB.angularDistance(ref[i].state.q_WB));
    }
    EXPECT_LT(max_dp, 1e-3) << c.type;
    EXPECT_LT(max_dq, 1e-4) << c.type;
  }
}

TEST(Runner, RepeatedRunsAreBitIdentical) {
  for (const IntegratorConfig& c : {IntegratorConfig(), Cvode()}) {
    const auto a = Aggressive(c), b = Aggressive(c);
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
      EXPECT_EQ(a[i].state.p_W_m, b[i].state.p_W_m);
      EXPECT_EQ(a[i].u, b[i].u);
    }
  }
}

// What is recorded never changes what is simulated: the log rate (100, 37 or 1 Hz; 37 Hz ticks
// fall between the 800 Hz rate ticks and are read from the dense output) and extra observers
// at other rates give bit-identical states at the common sample times and the same result.
TEST(Runner, LogRateAndObserversDoNotChangeThePhysics) {
  for (const IntegratorConfig& c : {IntegratorConfig(), Cvode()}) {
    RunResult r100, r37, r1, robs;
    const auto s100 = Aggressive(c, &r100, 100);
    const auto s37 = Aggressive(c, &r37, 37);
    const auto s1 = Aggressive(c, &r1, 1);
    CountingObserver o7(7), o3(3), o1000(1000);
    const auto sobs = Aggressive(c, &robs, 100, {&o7, &o3, &o1000});
    ASSERT_GT(o1000.times.size(), 4000u);
    for (const RunResult* r : {&r37, &r1, &robs}) {
      EXPECT_EQ(r->final_state.p_W_m, r100.final_state.p_W_m) << c.type;
      EXPECT_EQ(r->final_state.v_W_mps, r100.final_state.v_W_mps) << c.type;
      EXPECT_EQ(r->final_state.q_WB.coeffs(), r100.final_state.q_WB.coeffs()) << c.type;
      EXPECT_EQ(r->final_state.w_B_radps, r100.final_state.w_B_radps) << c.type;
      EXPECT_EQ(r->final_state.rotor, r100.final_state.rotor) << c.type;
      EXPECT_EQ(r->max_tilt_rad, r100.max_tilt_rad) << c.type;
      EXPECT_EQ(r->rate_ticks, r100.rate_ticks) << c.type;
      EXPECT_EQ(r->integrator_steps, r100.integrator_steps) << c.type;
    }
    // The 1 Hz samples (t = 0..5 s) are the 100 Hz samples at the same times, bit for bit;
    // so are the observed runs' samples.
    ASSERT_EQ(s1.size(), 6u);
    for (std::size_t i = 0; i < s1.size(); ++i) {
      EXPECT_EQ(s1[i].t_s, s100[100 * i].t_s);
      EXPECT_EQ(s1[i].state.p_W_m, s100[100 * i].state.p_W_m) << c.type << " t=" << s1[i].t_s;
      EXPECT_EQ(s1[i].state.q_WB.coeffs(), s100[100 * i].state.q_WB.coeffs());
    }
    ASSERT_EQ(sobs.size(), s100.size());
    for (std::size_t i = 0; i < s100.size(); ++i) EXPECT_EQ(sobs[i].state.p_W_m, s100[i].state.p_W_m);
    // 37 Hz: every 37th sample is a whole second, again the same state.
    EXPECT_EQ(s37[37].state.p_W_m, s100[100].state.p_W_m);
  }
}

// A run stopped at a tick between rate ticks (here the 30 Hz command source at t = 16/30 s)
// first gives the observers the interval up to that tick: a contact there wins.
TEST(Runner, ObserversCheckTheIntervalBeforeAStopBetweenRateTicks) {
  class StopAt final : public CommandSource {
   public:
    control::OffboardSetpoint Command(const TickContext& ctx, std::optional<Termination>* stop) override {
      if (ctx.t_s > 0.51) *stop = Termination{TerminationReason::kPolicyError, "stop"};
      return control::OffboardSetpoint{};
    }
  };
  // "Contact" once an interval reaches t = 0.533 s: inside [426/800, 16/30] only.
  class ContactAt final : public RunObserver {
   public:
    int rate_hz() const override { return 1; }
    std::optional<Termination> Tick(const TickContext&) override { return std::nullopt; }
    std::optional<Termination> AfterInterval(double, const PlantState&, double t1, const PlantState&) override {
      if (t1 >= 0.533) return Termination{TerminationReason::kHit, "contact"};
      return std::nullopt;
    }
  };
  const VehicleParams v;
  RunConfig cfg;
  cfg.duration_s = 1.0;
  StopAt stop;
  ContactAt contact;
  const RunResult r = RunClosedLoop(v, PaperPx4(), cfg, HoverState(v, {0, 0, -10}, 0), &stop, {&contact}, nullptr);
  EXPECT_EQ(r.termination, sim::TerminationReason::kHit) << r.message;
  EXPECT_DOUBLE_EQ(r.t_end_s, 16.0 / 30.0);
  // Without the contact, the stop is the command source's, at the same tick.
  const RunResult r2 = RunClosedLoop(v, PaperPx4(), cfg, HoverState(v, {0, 0, -10}, 0), &stop, {}, nullptr);
  EXPECT_EQ(r2.termination, sim::TerminationReason::kPolicyError);
  EXPECT_DOUBLE_EQ(r2.t_end_s, 16.0 / 30.0);
}

// A loop paused before commands and resumed (SteppedClosedLoop, as the RL environments drive
// it) does the same arithmetic as one run straight through: bit-identical samples and result,
// with a 37 Hz command source (its ticks fall between the 800 Hz rate ticks, inside integration
// intervals) and a 37 Hz log, on both integrators.
TEST(Runner, SteppedLoopPausedAtCommandsEqualsARunStraightThrough) {
  // Scripted commands that ask for a pause at every other command tick, counting the pauses.
  class Pausing final : public CommandSource {
   public:
    explicit Pausing(bool pause) : pause_(pause), script_({{0.0, {10, 0, 0}, 1.0}, {1.5, {-5, 8, -2}, -1.5}}) {}
    bool PauseBeforeCommand(const TickContext&) override { return pause_ && (calls_++ % 2 == 0); }
    control::OffboardSetpoint Command(const TickContext& ctx, std::optional<Termination>* stop) override {
      return script_.Command(ctx, stop);
    }
    int calls_ = 0;

   private:
    bool pause_;
    ScriptedCommands script_;
  };
  for (const IntegratorConfig& c : {IntegratorConfig(), Cvode()}) {
    const VehicleParams v;
    RunConfig cfg;
    cfg.duration_s = 3.0;
    cfg.integrator = c;
    cfg.rates.command_hz = 37;
    cfg.rates.log_hz = 37;
    Pausing straight(false), paused(true);
    Recorder ra, rb;
    CountingObserver oa(10), ob(10);
    const RunResult a = RunClosedLoop(v, PaperPx4(), cfg, HoverState(v, {0, 0, -30}, 0), &straight, {&oa}, &ra);
    std::vector<RunObserver*> observers{&ob};
    SteppedClosedLoop loop(v, PaperPx4(), cfg, HoverState(v, {0, 0, -30}, 0), &paused, observers, &rb);
    int pauses = 0;
    while (loop.Resume()) ++pauses;
    EXPECT_FALSE(loop.Resume());  // ended: stays ended
    const RunResult& b = loop.result();
    EXPECT_EQ(pauses, (3 * 37 + 2) / 2) << c.type;  // every other of the 112 command ticks (0..3 s)
    EXPECT_EQ(a.termination, b.termination);
    EXPECT_EQ(a.rate_ticks, b.rate_ticks);
    EXPECT_EQ(a.rhs_evaluations, b.rhs_evaluations);
    EXPECT_EQ(a.final_state.p_W_m, b.final_state.p_W_m) << c.type;
    EXPECT_EQ(a.final_state.q_WB.coeffs(), b.final_state.q_WB.coeffs()) << c.type;
    ASSERT_EQ(ra.samples.size(), rb.samples.size());
    for (std::size_t i = 0; i < ra.samples.size(); ++i) {
      EXPECT_EQ(ra.samples[i].state.v_W_mps, rb.samples[i].state.v_W_mps);
      EXPECT_EQ(ra.samples[i].u, rb.samples[i].u);
    }
    EXPECT_EQ(oa.times, ob.times);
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
  EXPECT_EQ(r.termination, sim::TerminationReason::kGroundCrash) << r.message;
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
  EXPECT_EQ(r.termination, sim::TerminationReason::kCompleted) << r.message;
  EXPECT_TRUE(rec.samples.back().landed);
  for (const auto& s : rec.samples) EXPECT_LE(s.state.p_W_m.z(), 1e-9);  // never below ground
}

}  // namespace
}  // namespace isim::sim

namespace isim::sim {
namespace {

// The termination reasons' one name table: every reason has its own name and reads back from it,
// and the two classes are the documented ones.
TEST(TerminationReason, NamesAreUniqueAndReadBackAndTheClassesAreTheDocumentedOnes) {
  std::set<std::string> names;
  for (int i = 0; i <= static_cast<int>(TerminationReason::kRunError); ++i) {
    const auto r = static_cast<TerminationReason>(i);
    const std::string& name = TerminationName(r);
    EXPECT_TRUE(names.insert(name).second) << name;
    EXPECT_EQ(ParseTerminationReason(name), r) << name;
    const bool run_error = name == "run_error" || name == "integrator_failure" || name == "non_finite_state";
    EXPECT_EQ(IsRunError(r), run_error) << name;
    EXPECT_EQ(IsTruncation(r), run_error || name == "completed") << name;
  }
  EXPECT_EQ(names.size(), 10u);
  EXPECT_EQ(ParseTerminationReason("hitt"), std::nullopt);
  EXPECT_EQ(ParseTerminationReason(""), std::nullopt);
}

}  // namespace
}  // namespace isim::sim
