// CVODE against the independent fixed-step RK4 over the same dynamics.
#include <cmath>

#include <gtest/gtest.h>

#include "isim/sim/integrator.hpp"
#include "isim/sim/plant.hpp"

namespace isim::sim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Rotor commands of an aggressive open-loop manoeuvre: differential thrust oscillations about
// all three axes around hover, changed at 800 Hz (zero-order hold).
std::array<double, 4> Command(const VehicleParams& p, int tick) {
  const double t = tick / 800.0, h = p.HoverCommand();
  const double roll = 0.012 * std::sin(2 * M_PI * 1.3 * t), pitch = 0.012 * std::sin(2 * M_PI * 0.9 * t + 1);
  const double yaw = 0.05 * std::sin(2 * M_PI * 0.5 * t), thr = 0.05 * std::sin(2 * M_PI * 0.7 * t);
  return {h + thr - roll + pitch + yaw, h + thr + roll - pitch + yaw, h + thr + roll + pitch - yaw,
          h + thr - roll - pitch - yaw};
}

PlantState Fly(const IntegratorConfig& cfg, const VehicleParams& p, double duration) {
  auto integ = MakeIntegrator(cfg, p);
  PlantState s = PlantState();
  s.p_W_m = {0, 0, -50};
  s.rotor.fill(p.HoverCommand());
  double x[kStateSize];
  s.Pack(x);
  integ->Reset(0, x);
  PlantInput in;
  const int n = static_cast<int>(std::lround(duration * 800));
  for (int k = 0; k < n; ++k) {
    in.u = Command(p, k);
    EXPECT_EQ(integ->Advance((k + 1) / 800.0, in, kInf), AdvanceStatus::kOk);
  }
  return PlantState::Unpack(integ->state());
}

TEST(Integrators, CvodeAndRk4AgreeOnAggressiveManoeuvre) {
  const VehicleParams p;
  IntegratorConfig cv;
  cv.type = "cvode";
  IntegratorConfig rk;
  rk.type = "rk4";
  rk.rk4_step_s = 0.001;
  const PlantState a = Fly(cv, p, 5.0), b = Fly(rk, p, 5.0);
  // The manoeuvre is aggressive: it tilts well over 20 degrees and moves metres.
  EXPECT_GT(TiltAngle(a.q_WB), 20 * M_PI / 180);
  EXPECT_GT((a.p_W_m - Eigen::Vector3d(0, 0, -50)).norm(), 1.0);
  EXPECT_LT((a.p_W_m - b.p_W_m).norm(), 1e-3);
  EXPECT_LT(a.q_WB.angularDistance(b.q_WB), 1e-4);
  EXPECT_LT((a.v_W_mps - b.v_W_mps).norm(), 1e-3);
}

// The default configuration (Adams, fixed point) against a tight BDF/Newton reference.
TEST(Integrators, DefaultCvodeAgreesWithTightBdf) {
  const VehicleParams p;
  IntegratorConfig bdf;
  bdf.cvode_method = "bdf";
  bdf.rtol = 1e-10;
  bdf.atol = 1e-12;
  const IntegratorConfig adams;
  ASSERT_EQ(adams.cvode_method, "adams");
  const PlantState a = Fly(bdf, p, 5.0), b = Fly(adams, p, 5.0);
  EXPECT_LT((a.p_W_m - b.p_W_m).norm(), 1e-3);
  EXPECT_LT(a.q_WB.angularDistance(b.q_WB), 1e-4);
}

TEST(Integrators, CvodeErrorIsReportedNotThrown) {
  const VehicleParams p;
  IntegratorConfig cfg;
  cfg.max_num_steps = 1;
  auto integ = MakeIntegrator(cfg, p);
  PlantState s;
  s.p_W_m = {0, 0, -50};
  double x[kStateSize];
  s.Pack(x);
  integ->Reset(0, x);
  PlantInput in;
  in.u.fill(1.0);
  EXPECT_EQ(integ->Advance(10.0, in, kInf), AdvanceStatus::kFailure);
  EXPECT_NE(integ->last_error().find("CV_TOO_MUCH_WORK"), std::string::npos) << integ->last_error();
}

}  // namespace
}  // namespace isim::sim
