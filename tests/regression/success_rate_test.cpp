// Regression tests on interception success rate: seeded Monte-Carlo campaigns of the shipped
// scenarios, for the paper's policy and the baselines, with the oracle sensor and (a short one)
// with the rendered camera and the detector in the loop.
//
// Thresholds are set below the figures measured when they were written (each written beside its
// threshold): a success-rate floor a few runs below the measured rate, median miss distances
// about doubled, and the final-speed floor of 14.5 m/s.
#include <algorithm>
#include <atomic>
#include <functional>
#include <thread>

#include <gtest/gtest.h>

#include "isim/campaign/run_one.hpp"
#include "isim/base/yaml_archive.hpp"
#include "isim/scenarios/scenario_file.hpp"

namespace isim::campaign {
using scenarios::LoadScenario;
using scenarios::Scenario;
using scenarios::LoadScenarioFromNode;
using scenarios::LoadCampaign;
using scenarios::PlanRun;
namespace {

struct Figures {
  int runs = 0, hits = 0;
  double median_miss_m = 0.0;
  double slowest_hit_mps = 1e9;
  double rate() const { return static_cast<double>(hits) / runs; }
};

// Flies the runs `only` (indices into the campaign's run list; empty: all `runs` runs per cell)
// of `scenario` (file under scenarios/), after `edit` on the base.
Figures Campaign(const std::string& scenario, int runs, const std::function<void(Scenario*)>& edit,
                 const std::vector<int>& only = {}) {
  const std::string path = std::string(ISIM_SOURCE_DIR) + "/scenarios/" + scenario;
  const YAML::Node root = LoadYamlNode(path);
  Scenario base = LoadScenarioFromNode(root, path);
  edit(&base);
  CampaignSpec spec = LoadCampaign(root, path, base);
  spec.runs = runs;
  std::vector<int> indices = only;
  if (indices.empty())
    for (int i = 0; i < spec.total_runs(); ++i) indices.push_back(i);
  std::vector<RunRecord> recs(indices.size());
  std::vector<std::thread> pool;
  std::atomic<int> next{0};
  for (int w = 0; w < 2; ++w)
    pool.emplace_back([&] {
      for (int k; (k = next.fetch_add(1)) < static_cast<int>(indices.size());)
        recs[k] = FlyRun(base, spec, PlanRun(spec, indices[k]));
    });
  for (auto& t : pool) t.join();
  Figures f;
  std::vector<double> miss;
  for (const auto& r : recs) {
    EXPECT_TRUE(r.intercept.measured) << "run " << r.spec.index << ": " << r.termination << " " << r.message;
    ++f.runs;
    f.hits += r.intercept.hit;
    miss.push_back(r.intercept.miss_distance_m);
    if (r.intercept.hit) f.slowest_hit_mps = std::min(f.slowest_hit_mps, r.intercept.speed_at_closest_mps);
  }
  std::sort(miss.begin(), miss.end());
  f.median_miss_m = miss[miss.size() / 2];
  ::testing::Test::RecordProperty("success_rate", std::to_string(f.rate()));
  ::testing::Test::RecordProperty("median_miss_m", std::to_string(f.median_miss_m));
  ::testing::Test::RecordProperty("slowest_hit_mps", std::to_string(f.slowest_hit_mps));
  std::printf("%s, %d %s flown: %d/%d hits, median miss %.4f m, slowest hit %.2f m/s\n", scenario.c_str(),
              f.runs, only.empty() ? "runs" : "chosen runs", f.hits, f.runs, f.median_miss_m, f.slowest_hit_mps);
  return f;
}

// Reduced offset sweep: measured 26/27 hits, median miss 0.085 m, slowest hit 14.73 m/s (with
// the portable distributions of base/random.hpp; the miss is the hardest cell, docs/performance.md); the floor lets 1 more of the 27 cells change outcome. Rendered camera: measured
// 10/10 hits, median 0.106 m, slowest 15.17 m/s; the floor lets 1 run change (llvmpipe and
// OpenCV versions shift detections by fractions of a pixel).
constexpr double kOffsetSweepMinSuccess = 25.0 / 27.0, kOffsetSweepMaxMedianMiss = 0.16;
constexpr double kRenderedMinSuccess = 0.9, kRenderedMaxMedianMiss = 0.23;

struct Case {
  std::string policy;
  int runs;
  double min_success, max_median_miss_m;
};

class SuccessRate : public ::testing::TestWithParam<Case> {};

// paper_balloon_15ms: balloon anywhere in a 10 x 16 x 4 m box 35-45 m ahead; oracle sensor with
// 1 px noise and 2 % dropout. Measured: all runs hit for every policy; median miss 0.090 m
// paper_nn, 0.041 ibvs, 0.060 pn, 0.045 pursuit; slowest closest approach 15.08, 15.04, 14.96,
// 15.48 m/s. The floor 0.95 lets ~5 % of the runs change outcome.
TEST_P(SuccessRate, PaperBalloonCampaign) {
  const Case c = GetParam();
  const Figures f = Campaign("paper_balloon_15ms.yaml", c.runs, [&](Scenario* s) { s->policy.params = policy::DefaultPolicyParams(c.policy); });
  EXPECT_GE(f.rate(), c.min_success) << c.policy;
  EXPECT_LE(f.median_miss_m, c.max_median_miss_m) << c.policy;
  EXPECT_GE(f.slowest_hit_mps, 14.5) << c.policy;
}

INSTANTIATE_TEST_SUITE_P(Policies, SuccessRate,
                         ::testing::Values(Case{"paper_nn", 200, 0.95, 0.19}, Case{"ibvs", 50, 0.95, 0.07},
                                           Case{"pn", 50, 0.95, 0.11}, Case{"pursuit", 50, 0.95, 0.09}),
                         [](const ::testing::TestParamInfo<Case>& i) { return i.param.policy; });

// offset_sweep reduced to one run per cell: 27 cells of bearing (-30, 0, 30 deg), elevation
// (0, 3, 6 m up) and distance (25, 40, 55 m).
TEST(SuccessRate, ReducedOffsetSweepPaperNn) {
  const Figures f = Campaign("offset_sweep.yaml", 1, [](Scenario*) {});
  EXPECT_GE(f.rate(), kOffsetSweepMinSuccess);
  EXPECT_LE(f.median_miss_m, kOffsetSweepMaxMedianMiss);
  EXPECT_GE(f.slowest_hit_mps, 14.5);
}

// The camera in the loop: the paper scenario with the rendered strapdown view (EGL or OSMesa,
// llvmpipe) and the OpenCV detector instead of the oracle, 10 runs.
TEST(SuccessRate, RenderedSensorPaperNn) {
  const Figures f = Campaign("paper_balloon_15ms.yaml", 10, [](Scenario* s) { s->sensor.source = "render"; });
  EXPECT_GE(f.rate(), kRenderedMinSuccess);
  EXPECT_LE(f.median_miss_m, kRenderedMaxMedianMiss);
  EXPECT_GE(f.slowest_hit_mps, 14.5);
}

// Learned detection in the loop: the shipped ONNX detector (render/models/balloon_detector.onnx)
// on the rendered view, then with motion blur, lens distortion and sensor noise on. Measured
// (100 runs each, docs/detection.md): 100/100 hits, median miss 0.090 m clean and
// 0.088 m with the effects (the 10 runs here: 10/10, 0.108 and 0.105 m); the floors are the
// rendered camera's.
TEST(SuccessRate, LearnedDetectorPaperNn) {
  const Figures f = Campaign("paper_balloon_15ms_learned.yaml", 10, [](Scenario*) {});
  EXPECT_GE(f.rate(), kRenderedMinSuccess);
  EXPECT_LE(f.median_miss_m, kRenderedMaxMedianMiss);
  EXPECT_GE(f.slowest_hit_mps, 14.5);
}

TEST(SuccessRate, LearnedDetectorWithCameraEffectsPaperNn) {
  const Figures f = Campaign("paper_balloon_15ms_learned_effects.yaml", 10, [](Scenario*) {});
  EXPECT_GE(f.rate(), kRenderedMinSuccess);
  EXPECT_LE(f.median_miss_m, kRenderedMaxMedianMiss);
  EXPECT_GE(f.slowest_hit_mps, 14.5);
}

// The perception benchmark (scenarios/perception_far_clutter_*.yaml, README "Perception
// benchmark"): the balloon 80-150 m out past red distractors. Measured over its 50-run
// campaigns: the oracle 50/50, the HSV detector 0/50 (it takes the red signs, roofs and vehicles
// for the balloon). The entry keeps the benchmark what it is: flyable with perfect perception
// (the floor lets 2 of the 20 oracle runs change) and a failure for the colour threshold (at most
// 1 of its first 4 runs may hit).
TEST(SuccessRate, PerceptionBenchmarkOracleFlies) {
  const Figures f = Campaign("perception_far_clutter_oracle.yaml", 20, [](Scenario*) {});
  EXPECT_GE(f.rate(), 0.9);
  EXPECT_GE(f.slowest_hit_mps, 14.5);
}

TEST(SuccessRate, PerceptionBenchmarkDefeatsTheColourThreshold) {
  const Figures f = Campaign("perception_far_clutter_hsv.yaml", 4, [](Scenario*) {});
  EXPECT_LE(f.hits, 1);
}

// The learned detector trained on the new world (render/models/balloon_detector_world.onnx) with
// the colour check and the stabilised tracker flies the benchmark where the colour threshold
// cannot: 48 of the 50 runs hit. The entry flies runs 0 and 1 and the five that the sensor lost
// without the colour check and the stabilisation (37/50 then): 9, 10 and 16 collided with the
// yellow balloon the track started on, 14 and 17 exceeded the speed limit after a coasted
// prediction ran off with the vehicle's pitch. Measured 5/7: runs 16 and 17 are the campaign's
// two misses (their tracks start on a red distractor, a box of 180-190 px by 45 m, and turn to
// the balloon only inside 40 m, too late: the network's command exceeds the vehicle's limits);
// the floor lets one more change. The slowest hit is 14.99 m/s.
TEST(SuccessRate, PerceptionBenchmarkLearnedTrackFlies) {
  const Figures f = Campaign("perception_far_clutter_learned_track.yaml", 50, [](Scenario*) {},
                             {0, 1, 9, 10, 14, 16, 17});
  EXPECT_EQ(f.runs, 7);
  EXPECT_GE(f.hits, 4);
  EXPECT_GE(f.slowest_hit_mps, 14.5);
}

}  // namespace
}  // namespace isim::campaign
