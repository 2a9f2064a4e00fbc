// Acceptance: with the oracle sensor (no GL), paper_nn, ibvs, pn (and pursuit) each hit a
// static balloon 40 m ahead, 5 m to the side and 3 m up, at a final speed >= 14 m/s.
#include <gtest/gtest.h>

#include "isim/flight/fly.hpp"
#include "isim/scenarios/scenario_file.hpp"

namespace isim::flight {
using scenarios::LoadScenario;
using scenarios::Scenario;
namespace {

class ClosedLoop : public ::testing::TestWithParam<std::string> {};

TEST_P(ClosedLoop, HitsTheStaticBalloonAtSpeed) {
  Scenario s = LoadScenario(std::string(ISIM_SOURCE_DIR) + "/scenarios/paper_balloon_15ms.yaml");
  ASSERT_EQ(s.sensor.source, "oracle");
  ASSERT_EQ(s.target.position_ned_m - s.initial.position_ned_m, Eigen::Vector3d(40, 5, -3));
  s.policy.params = policy::DefaultPolicyParams(GetParam());
  InterceptSummary icpt;
  const sim::RunResult r = FlyScenario(s, nullptr, &icpt, 1);
  ASSERT_TRUE(icpt.measured);
  EXPECT_EQ(r.termination, sim::TerminationReason::kHit) << r.message;
  EXPECT_LT(icpt.miss_distance_m, s.target.radius_m + s.vehicle.params.collision_radius_m);
  EXPECT_GE(icpt.speed_at_closest_mps, 14.0);
  RecordProperty("miss_distance_m", std::to_string(icpt.miss_distance_m));
}

INSTANTIATE_TEST_SUITE_P(Policies, ClosedLoop, ::testing::Values("paper_nn", "ibvs", "pn", "pursuit"));

TEST(ClosedLoopErrors, ExcessiveActionIsAPolicyError) {
  Scenario s = LoadScenario(std::string(ISIM_SOURCE_DIR) + "/scenarios/paper_balloon_15ms.yaml");
  s.policy.params = policy::PursuitParams{};
  s.policy.max_speed_mps = 5.0;  // pursuit asks for up to 15 m/s
  const sim::RunResult r = FlyScenario(s, nullptr, nullptr, 1);
  EXPECT_EQ(r.termination, sim::TerminationReason::kPolicyError);
  EXPECT_NE(r.message.find("exceeded the limits"), std::string::npos) << r.message;
}

}  // namespace
}  // namespace isim::flight
