// The plug-in path end to end: policy.type plugin / torchscript in a scenario intercepts the
// paper's balloon like the built-in pursuit law they implement; a throwing plug-in ends the run
// with reason policy_error and its message.
#include <gtest/gtest.h>

#include "isim/flight/fly.hpp"
#include "isim/base/errors.hpp"
#include "isim/scenarios/scenario_file.hpp"
#include "tiny_modules.hpp"

namespace isim::flight {
using scenarios::LoadScenario;
using scenarios::Scenario;
namespace {

Scenario Paper() {
  return LoadScenario(std::string(ISIM_SOURCE_DIR) + "/scenarios/paper_balloon_15ms.yaml");
}

void ExpectHit(const Scenario& s) {
  InterceptSummary icpt;
  const sim::RunResult r = FlyScenario(s, nullptr, &icpt, 3);
  EXPECT_EQ(r.termination, sim::TerminationReason::kHit) << r.message;
  EXPECT_LT(icpt.miss_distance_m, s.target.radius_m + s.vehicle.params.collision_radius_m);
  EXPECT_GE(icpt.speed_at_closest_mps, 14.0);
}

TEST(PluginFlight, SharedLibraryPluginHitsTheBalloon) {
  Scenario s = Paper();
  s.policy.params = policy::PluginParams{ISIM_EXAMPLE_PLUGIN, "k=0.002"};
  ExpectHit(s);
}

TEST(PluginFlight, TorchScriptModuleHitsTheBalloon) {
  Scenario s = Paper();
  policy::TorchScriptParams ts;
  ts.path = policy::testing::SaveTinyPursuit(::testing::TempDir() + "/tiny_pursuit.pt");
  s.policy.params = ts;
  ExpectHit(s);
}

TEST(PluginFlight, ThrowingPluginEndsTheRunWithPolicyError) {
  Scenario s = Paper();
  s.policy.params = policy::PluginParams{ISIM_EXAMPLE_PLUGIN, "throw=5"};
  const sim::RunResult r = FlyScenario(s, nullptr, nullptr, 3);
  EXPECT_EQ(r.termination, sim::TerminationReason::kPolicyError);
  EXPECT_FALSE(r.message.empty());
}

TEST(PluginFlight, BadPluginPathIsInputErrorNamingIt) {
  Scenario s = Paper();
  s.policy.params = policy::PluginParams{"no_such_plugin.so", ""};
  try {
    FlyScenario(s, nullptr, nullptr, 3);
    FAIL() << "no error";
  } catch (const isim::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_plugin.so"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace isim::flight
