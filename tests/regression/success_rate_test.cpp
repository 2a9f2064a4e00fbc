// Seeded Monte-Carlo campaigns of scenarios/paper_balloon_15ms.yaml (oracle sensor with 1 px
// noise and 2 % dropout; balloon anywhere in a 10 x 16 x 4 m box 35-45 m ahead). Thresholds
// are set below the figures measured when they were written (all runs hit for every policy;
// median miss 0.095 m paper_nn, 0.033 ibvs, 0.055 pn, 0.042 pursuit; slowest closest approach
// 15.06, 15.04, 14.90, 15.49 m/s) with margins for platform differences: a success rate
// >= 0.95 allows ~5 % of runs to change outcome, the medians double, the speed floor is the
// issue's 14.5 m/s.
#include <filesystem>
#include <atomic>
#include <fstream>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "isim/scenarios/campaign.hpp"
#include "isim/scenarios/yaml_archive.hpp"

namespace isim::scenarios {
namespace {

struct Case {
  std::string policy;
  int runs;
  double min_success, max_median_miss_m;
};

class SuccessRate : public ::testing::TestWithParam<Case> {};

TEST_P(SuccessRate, PaperBalloonCampaign) {
  const Case c = GetParam();
  const std::string scenario = std::string(ISIM_SOURCE_DIR) + "/scenarios/paper_balloon_15ms.yaml";
  const YAML::Node root = LoadYamlNode(scenario);
  Scenario base = LoadScenarioFromNode(root, scenario);
  base.policy.type = c.policy;
  CampaignSpec spec = LoadCampaign(root, scenario, base);
  spec.runs = c.runs;
  // Fly every run (both cores) and collect the figures.
  std::vector<RunRecord> recs(spec.total_runs());
  std::vector<std::thread> pool;
  std::atomic<int> next{0};
  for (int w = 0; w < 2; ++w)
    pool.emplace_back([&] {
      for (int i; (i = next.fetch_add(1)) < spec.total_runs();) recs[i] = FlyRun(base, spec, PlanRun(spec, i));
    });
  for (auto& t : pool) t.join();
  int hits = 0;
  std::vector<double> miss;
  double slowest = 1e9;
  for (const auto& r : recs) {
    hits += r.intercept.hit;
    ASSERT_TRUE(r.intercept.measured);
    miss.push_back(r.intercept.miss_distance_m);
    if (r.intercept.hit) slowest = std::min(slowest, r.intercept.speed_at_closest_mps);
  }
  std::sort(miss.begin(), miss.end());
  const double rate = static_cast<double>(hits) / recs.size();
  const double median = miss[miss.size() / 2];
  RecordProperty("success_rate", std::to_string(rate));
  RecordProperty("median_miss_m", std::to_string(median));
  EXPECT_GE(rate, c.min_success) << c.policy;
  EXPECT_LE(median, c.max_median_miss_m) << c.policy;
  EXPECT_GE(slowest, 14.5) << c.policy;
}

INSTANTIATE_TEST_SUITE_P(Policies, SuccessRate,
                         ::testing::Values(Case{"paper_nn", 200, 0.95, 0.19}, Case{"ibvs", 50, 0.95, 0.07},
                                           Case{"pn", 50, 0.95, 0.11}, Case{"pursuit", 50, 0.95, 0.09}),
                         [](const ::testing::TestParamInfo<Case>& i) { return i.param.policy; });

}  // namespace
}  // namespace isim::scenarios
