// The integrators against a tight CVODE-BDF reference over the same dynamics: accuracy of the
// default RK4 and of CVODE's default tolerances, the exact rotor response, dense output that
// matches the reference inside intervals and does not change the integration.
#include <cmath>
#include <cstdio>
#include <vector>

#include <gtest/gtest.h>

#include "isim/sim/integrator.hpp"
#include "isim/sim/plant.hpp"
#include "start_integrator.hpp"

namespace isim::sim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kTick = 1.0 / 800.0;

// Rotor commands of an aggressive open-loop manoeuvre: differential thrust oscillations about
// all three axes around hover, changed at 800 Hz (zero-order hold).
std::array<double, 4> Command(const VehicleParams& p, int tick) {
  const double t = tick * kTick, h = p.HoverCommand();
  const double roll = 0.012 * std::sin(2 * M_PI * 1.3 * t), pitch = 0.012 * std::sin(2 * M_PI * 0.9 * t + 1);
  const double yaw = 0.05 * std::sin(2 * M_PI * 0.5 * t), thr = 0.05 * std::sin(2 * M_PI * 0.7 * t);
  return {h + thr - roll + pitch + yaw, h + thr + roll - pitch + yaw, h + thr + roll + pitch - yaw,
          h + thr - roll - pitch - yaw};
}

// Flies the manoeuvre; records the state at every tick and, with `dense_per_tick` > 0, that many
// dense outputs inside every tick (their times in *dense_t, states in *dense_x).
std::vector<PlantState> Fly(const IntegratorConfig& cfg, const VehicleParams& p, double duration,
                            int dense_per_tick = 0, std::vector<double>* dense_t = nullptr,
                            std::vector<PlantState>* dense_x = nullptr) {
  PlantState s;
  s.p_W_m = {0, 0, -50};
  s.rotor.fill(p.HoverCommand());
  auto integ = StartFrom(MakeIntegrator(cfg, p, kTick), s);
  PlantInput in;
  std::vector<PlantState> out{s};
  const int n = static_cast<int>(std::lround(duration * 800));
  std::vector<double> t_in(dense_per_tick), x_in(dense_per_tick * kStateSize);
  for (int k = 0; k < n; ++k) {
    in.u = Command(p, k);
    for (int i = 0; i < dense_per_tick; ++i) t_in[i] = (k + (i + 1.0) / (dense_per_tick + 1)) * kTick;
    int filled = 0;
    const DenseRequest req{t_in.data(), dense_per_tick, x_in.data(), &filled};
    EXPECT_EQ(integ->Advance((k + 1) * kTick, in, kInf, req), AdvanceStatus::kOk);
    EXPECT_EQ(filled, dense_per_tick);
    for (int i = 0; i < filled && dense_t; ++i) {
      dense_t->push_back(t_in[i]);
      dense_x->push_back(PlantState::Unpack(x_in.data() + i * kStateSize));
    }
    out.push_back(StateOf(*integ));
  }
  return out;
}

struct Deviation {
  double position_m = 0, attitude_rad = 0, velocity_mps = 0;
};
Deviation MaxDeviation(const std::vector<PlantState>& a, const std::vector<PlantState>& b) {
  Deviation d;
  EXPECT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) {
    d.position_m = std::max(d.position_m, (a[i].p_W_m - b[i].p_W_m).norm());
    d.attitude_rad = std::max(d.attitude_rad, a[i].q_WB.angularDistance(b[i].q_WB));
    d.velocity_mps = std::max(d.velocity_mps, (a[i].v_W_mps - b[i].v_W_mps).norm());
  }
  return d;
}

class Manoeuvre : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { reference_ = new std::vector<PlantState>(Fly(IntegratorConfig::Reference(), {}, 5.0)); }
  static void TearDownTestSuite() { delete reference_; }
  static const std::vector<PlantState>& reference() { return *reference_; }
  static std::vector<PlantState>* reference_;
};
std::vector<PlantState>* Manoeuvre::reference_ = nullptr;

// The manoeuvre is aggressive: it tilts well over 20 degrees and moves metres.
TEST_F(Manoeuvre, IsAggressive) {
  double max_tilt = 0;
  for (const auto& s : reference()) max_tilt = std::max(max_tilt, TiltAngle(s.q_WB));
  EXPECT_GT(max_tilt, 20 * M_PI / 180);
  EXPECT_GT((reference().back().p_W_m - Eigen::Vector3d(0, 0, -50)).norm(), 1.0);
}

// The default integrator (RK4, one step per 800 Hz tick) within 1 mm and 1e-4 rad of the
// reference at every tick.
TEST_F(Manoeuvre, DefaultRk4AgreesWithTightBdf) {
  const IntegratorConfig rk4;
  ASSERT_EQ(rk4.type, "rk4");
  const Deviation d = MaxDeviation(Fly(rk4, {}, 5.0), reference());
  EXPECT_LT(d.position_m, 1e-3);
  EXPECT_LT(d.attitude_rad, 1e-4);
  EXPECT_LT(d.velocity_mps, 1e-3);
  RecordProperty("rk4_max_position_error_m", std::to_string(d.position_m));
}

// CVODE with its default tolerances meets the same bounds.
TEST_F(Manoeuvre, DefaultCvodeAgreesWithTightBdf) {
  IntegratorConfig cv;
  cv.type = "cvode";
  const Deviation d = MaxDeviation(Fly(cv, {}, 5.0), reference());
  EXPECT_LT(d.position_m, 1e-3);
  EXPECT_LT(d.attitude_rad, 1e-4);
  EXPECT_LT(d.velocity_mps, 1e-3);
}

// Dense output inside the ticks agrees with the reference's states at the same times (the
// reference integrated to them as grid points) and asking for it changes nothing.
TEST_F(Manoeuvre, DenseOutputMatchesTheReferenceAndChangesNothing) {
  for (const std::string type : {"rk4", "cvode"}) {
    IntegratorConfig cfg;
    cfg.type = type;
    std::vector<double> t;
    std::vector<PlantState> xs;
    const std::vector<PlantState> with = Fly(cfg, {}, 1.0, 3, &t, &xs);
    const std::vector<PlantState> without = Fly(cfg, {}, 1.0);
    ASSERT_EQ(with.size(), without.size());
    for (std::size_t i = 0; i < with.size(); ++i) {
      ASSERT_EQ(with[i].p_W_m, without[i].p_W_m) << type << " tick " << i;
      ASSERT_EQ(with[i].q_WB.coeffs(), without[i].q_WB.coeffs()) << type << " tick " << i;
    }
    // The reference at the dense times: its own interpolant (rtol 1e-11) at 1/4, 1/2, 3/4 of every tick.
    std::vector<double> rt;
    std::vector<PlantState> rx;
    Fly(IntegratorConfig::Reference(), {}, 1.0, 3, &rt, &rx);
    ASSERT_EQ(rt, t);
    double worst_p = 0, worst_q = 0, worst_r = 0;
    for (std::size_t i = 0; i < xs.size(); ++i) {
      worst_p = std::max(worst_p, (xs[i].p_W_m - rx[i].p_W_m).norm());
      worst_q = std::max(worst_q, xs[i].q_WB.angularDistance(rx[i].q_WB));
      for (int r = 0; r < 4; ++r) worst_r = std::max(worst_r, std::abs(xs[i].rotor[r] - rx[i].rotor[r]));
    }
    // Against the reference, the dense states are as accurate as the grid states.
    const Deviation grid = MaxDeviation(with, Fly(IntegratorConfig::Reference(), {}, 1.0));
    std::printf("%s: dense %.3g m %.3g rad, grid %.3g m %.3g rad\n", type.c_str(), worst_p, worst_q, grid.position_m, grid.attitude_rad);
    EXPECT_LT(worst_p, std::max(1e-6, 2 * grid.position_m)) << type;
    EXPECT_LT(worst_q, std::max(1e-7, 2 * grid.attitude_rad)) << type;
    EXPECT_LT(worst_r, 1e-12) << type;
  }
}

// Under a held command the rotor states follow u + (r0 - u) exp(-t / tau) exactly, over
// intervals of any length, and are continuous across a change of command.
TEST(Integrators, RotorStatesFollowTheExactFirstOrderResponse) {
  const VehicleParams p;
  for (const std::string type : {"rk4", "cvode"}) {
    IntegratorConfig cfg;
    cfg.type = type;
    PlantState s;
    s.p_W_m = {0, 0, -100};
    s.rotor = {0.1, 0.2, 0.3, 0.4};
    auto integ = StartFrom(MakeIntegrator(cfg, p, kTick), s);
    PlantInput in;
    in.u = {0.5, 0.5, 0.5, 0.5};
    const double tau = p.rotor_time_constant_s;
    for (int k = 1; k <= 40; ++k) {
      ASSERT_EQ(integ->Advance(k * kTick, in, kInf), AdvanceStatus::kOk);
      for (int i = 0; i < 4; ++i)
        EXPECT_NEAR(integ->state()[kRotor + i], 0.5 + (s.rotor[i] - 0.5) * std::exp(-k * kTick / tau), 1e-14)
            << type;
    }
    // One long interval: the same closed form.
    double r_mid[4];
    for (int i = 0; i < 4; ++i) r_mid[i] = integ->state()[kRotor + i];
    in.u = {0.0, 1.0, 0.25, 0.75};
    ASSERT_EQ(integ->Advance(40 * kTick + 0.2, in, kInf), AdvanceStatus::kOk);
    for (int i = 0; i < 4; ++i)
      EXPECT_NEAR(integ->state()[kRotor + i], in.u[i] + (r_mid[i] - in.u[i]) * std::exp(-0.2 / tau), 1e-13) << type;
  }
}

TEST(Integrators, CvodeErrorIsReportedNotThrown) {
  const VehicleParams p;
  IntegratorConfig cfg;
  cfg.type = "cvode";
  cfg.max_num_steps = 1;
  PlantState s;
  s.p_W_m = {0, 0, -50};
  auto integ = StartFrom(MakeIntegrator(cfg, p), s);
  PlantInput in;
  in.u.fill(1.0);
  EXPECT_EQ(integ->Advance(10.0, in, kInf), AdvanceStatus::kFailure);
  EXPECT_NE(integ->last_error().find("CV_TOO_MUCH_WORK"), std::string::npos) << integ->last_error();
}

}  // namespace
}  // namespace isim::sim
