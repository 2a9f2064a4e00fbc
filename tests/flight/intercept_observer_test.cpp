// The interception observer on analytic motion: the continuous closest approach against the
// closed form of a straight-line pass, contact found between two samples, the impact offset,
// and obstacle contact in a full flight.
#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "isim/flight/fly.hpp"
#include "isim/flight/intercept_observer.hpp"
#include "isim/scenarios/scenario_file.hpp"

namespace isim::flight {
using scenarios::LoadScenario;
using scenarios::Scenario;
namespace {

Scenario BalloonScenario(const Eigen::Vector3d& target, const Eigen::Vector3d& target_v = Eigen::Vector3d::Zero()) {
  Scenario s;
  s.target.present = true;
  s.target.position_ned_m = target;
  s.target.radius_m = 0.15;
  if (target_v.norm() > 0) {
    s.target.motion.type = "constant_velocity";
    s.target.motion.velocity_ned_mps = target_v;
  }
  s.vehicle.params.collision_radius_m = 0.30;
  s.scene.distractors.clear();
  return s;
}

sim::PlantState At(const Eigen::Vector3d& p, const Eigen::Vector3d& v) {
  sim::PlantState x;
  x.p_W_m = p;
  x.v_W_mps = v;
  return x;
}

// Feeds the observer a straight line p(t) = p0 + v t in steps of dt until it ends the run.
std::optional<sim::Termination> Fly(InterceptObserver* o, const Eigen::Vector3d& p0, const Eigen::Vector3d& v,
                                    double dt, double t_end) {
  for (double t = 0; t < t_end; t += dt)
    if (auto stop = o->AfterInterval(t, At(p0 + v * t, v), t + dt, At(p0 + v * (t + dt), v))) return stop;
  return std::nullopt;
}

TEST(InterceptObserver, StraightPassMissDistanceIsTheClosedForm) {
  const Eigen::Vector3d c(40, 5, -13);
  for (double dt : {0.001, 0.0333, 0.25}) {
    const Scenario s = BalloonScenario(c);
    const RunWorld world = MakeRunWorld(s, 1);
    InterceptObserver o(s, world);
    const Eigen::Vector3d p0(0, 0, -10), v(15, 0.9, -0.3);  // passes ~1.6 m from the balloon
    const auto stop = Fly(&o, p0, v, dt, 6.0);
    // Closed form: perpendicular distance of c from the line, at t* = (c - p0).v / |v|^2.
    const Eigen::Vector3d r = c - p0;
    const double t_star = r.dot(v) / v.squaredNorm();
    const double d_star = (r - t_star * v).norm();
    ASSERT_GT(d_star, 0.45);
    EXPECT_FALSE(o.hit());
    EXPECT_NEAR(o.miss_distance_m(), d_star, 1e-9) << dt;
    EXPECT_NEAR(o.time_to_closest_s(), t_star, 1e-9) << dt;
    EXPECT_NEAR(o.speed_at_closest_mps(), v.norm(), 1e-9);
    // The offset at closest approach is normal to the relative velocity and of the miss length.
    EXPECT_NEAR(o.offset_at_closest().dot(v.normalized()), 0.0, 1e-9);
    EXPECT_NEAR(o.offset_at_closest().norm(), d_star, 1e-9);
    ASSERT_TRUE(stop.has_value());
    EXPECT_EQ(stop->reason, sim::TerminationReason::kTargetPassed);
  }
}

TEST(InterceptObserver, MovingTargetClosedForm) {
  const Eigen::Vector3d c0(40, 5, -13), vt(0, -2, 0.5);
  const Scenario s = BalloonScenario(c0, vt);
  const RunWorld world = MakeRunWorld(s, 1);
  InterceptObserver o(s, world);
  const Eigen::Vector3d p0(0, 0, -10), v(14, 0.8, -0.4);
  Fly(&o, p0, v, 0.02, 6.0);
  const Eigen::Vector3d r = c0 - p0, w = v - vt;  // relative motion
  const double t_star = r.dot(w) / w.squaredNorm();
  EXPECT_NEAR(o.miss_distance_m(), (r - t_star * w).norm(), 1e-9);
  EXPECT_NEAR(o.time_to_closest_s(), t_star, 1e-9);
}

TEST(InterceptObserver, TwentyMetresPerSecondPassBetweenTwoStepsIsAHit) {
  // Steps of 0.1 s at 20 m/s: 2 m per step; the samples straddle the balloon 1 m either side.
  const Eigen::Vector3d c(41, 0.2, -10);
  const Scenario s = BalloonScenario(c);
  const RunWorld world = MakeRunWorld(s, 1);
  InterceptObserver o(s, world);
  const Eigen::Vector3d p0(0, 0, -10), v(20, 0, 0);
  for (double t = 0; t < 3.0; t += 0.1)
    EXPECT_GT(((p0 + v * t) - c).norm(), 0.45) << "a sample is within reach at t=" << t;
  const auto stop = Fly(&o, p0, v, 0.1, 3.0);
  ASSERT_TRUE(stop.has_value());
  EXPECT_EQ(stop->reason, sim::TerminationReason::kHit);
  EXPECT_TRUE(o.hit());
  EXPECT_NEAR(o.miss_distance_m(), 0.2, 1e-9);       // perpendicular distance of the line
  EXPECT_NEAR(o.time_to_closest_s(), 41.0 / 20.0, 1e-9);
}

TEST(InterceptObserver, GrazingPassJustOutsideIsNoHit) {
  const Eigen::Vector3d c(41, 0.46, -10);
  const Scenario s = BalloonScenario(c);
  const RunWorld world = MakeRunWorld(s, 1);
  InterceptObserver o(s, world);
  Fly(&o, {0, 0, -10}, {20, 0, 0}, 0.1, 3.0);
  EXPECT_FALSE(o.hit());
  EXPECT_NEAR(o.miss_distance_m(), 0.46, 1e-9);
}

// The paper scenario's free flight (no obstacles in the way): where it first reaches 20 m north,
// and its highest point (most negative down) between 15 and 25 m north.
struct FreeFlight {
  Eigen::Vector3d at20 = Eigen::Vector3d::Zero();
  double highest_down_m = 0.0;
};
FreeFlight FlyFree(const Scenario& s) {
  TrajectoryRecorder free;
  FlyScenario(s, &free, nullptr, 1);
  FreeFlight out;
  for (const auto& smp : free.samples) {
    const Eigen::Vector3d& p = smp.state.p_W_m;
    if (p.x() >= 20.0 && out.at20.x() == 0.0) out.at20 = p;
    if (p.x() >= 15.0 && p.x() <= 25.0) out.highest_down_m = std::min(out.highest_down_m, p.z());
  }
  return out;
}

// A pole where the free flight passes 20 m along the approach ends the run there.
TEST(InterceptFlight, PoleOnTheWayIsACollision) {
  Scenario s = LoadScenario(std::string(ISIM_SOURCE_DIR) + "/scenarios/paper_balloon_15ms.yaml");
  const Eigen::Vector3d at20 = FlyFree(s).at20;
  ASSERT_GE(at20.x(), 20.0);
  render::DistractorConfig pole;
  pole.kind = "pole";
  pole.base_W_m = {at20.x(), at20.y(), 0};
  pole.radius_m = 0.4;
  pole.height_m = 20;
  s.scene.distractors = {pole};
  InterceptSummary icpt;
  const sim::RunResult r = FlyScenario(s, nullptr, &icpt, 1);
  EXPECT_EQ(r.termination, sim::TerminationReason::kCollision);
  EXPECT_NE(r.message.find("scene.distractors[0] (pole)"), std::string::npos) << r.message;
  EXPECT_FALSE(icpt.hit);
  // It happened near the pole: about 20 m along the approach.
  EXPECT_NEAR(r.final_state.p_W_m.x(), 20.0, 1.5);
}

// A power line strung across the approach at the vehicle's height (its sagging middle where the
// free flight passes x = 20 m) is a collision; the same line strung 3 m higher, clear of the
// flight by more than the vehicle's radius, is not.
TEST(InterceptFlight, WireAcrossTheWayIsACollision) {
  Scenario s = LoadScenario(std::string(ISIM_SOURCE_DIR) + "/scenarios/paper_balloon_15ms.yaml");
  const FreeFlight free = FlyFree(s);
  const Eigen::Vector3d at20 = free.at20;
  const double highest = free.highest_down_m;
  ASSERT_GE(at20.x(), 20.0);
  render::DistractorConfig wire;
  wire.kind = "wire";
  wire.base_W_m = {at20.x(), at20.y() - 30.0, 0};
  wire.end_W_m = {at20.x(), at20.y() + 30.0, 0};
  wire.sag_m = 2.0;
  wire.height_m = -at20.z() + wire.sag_m;  // the middle at the flight's height
  wire.radius_m = 0.01;
  s.scene.distractors = {wire};
  InterceptSummary icpt;
  const sim::RunResult r = FlyScenario(s, nullptr, &icpt, 1);
  EXPECT_EQ(r.termination, sim::TerminationReason::kCollision);
  EXPECT_NE(r.message.find("scene.distractors[0] (wire)"), std::string::npos) << r.message;
  EXPECT_NEAR(r.final_state.p_W_m.x(), 20.0, 1.5);
  // Raised so that its lowest point is 3 m above the flight's highest point near it: no contact.
  s.scene.distractors[0].height_m = -highest + wire.sag_m + 3.0;
  const sim::RunResult clear = FlyScenario(s, nullptr, &icpt, 1);
  EXPECT_NE(clear.termination, sim::TerminationReason::kCollision) << clear.message;
}

}  // namespace
}  // namespace isim::flight
