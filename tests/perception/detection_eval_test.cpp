// interceptsim detection (perception/detection_eval.hpp): AP against a hand-worked ranking, the
// HSV detector on frames whose balloon is its exact ellipse (the null back-end), bad input.
#include <cmath>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "../support/cli_runner.hpp"
#include "isim/base/errors.hpp"
#include "isim/perception/dataset.hpp"
#include "isim/perception/detection_eval.hpp"

namespace isim::perception {
namespace {

using isim::testing::FreshPath;
using isim::testing::RunCommand;
using isim::testing::Slurp;

const std::string kScenario = std::string(ISIM_SOURCE_DIR) + "/scenarios/detector_dataset.yaml";

TEST(DetectionEval, AveragePrecisionIsTheAreaUnderTheInterpolatedCurve) {
  // Ranked: hit, false, hit against 3 objects. Precision 1, 1/2, 2/3 at recall 1/3, 1/3, 2/3;
  // the envelope lifts the second to 2/3: AP = 1/3 * 1 + 1/3 * 2/3.
  EXPECT_NEAR(AveragePrecision({{0.7, true}, {0.9, true}, {0.8, false}}, 3), 1.0 / 3 + 2.0 / 9, 1e-12);
  EXPECT_DOUBLE_EQ(AveragePrecision({{0.5, true}, {0.4, true}}, 2), 1.0);
  EXPECT_DOUBLE_EQ(AveragePrecision({{0.5, false}}, 1), 0.0);
  EXPECT_DOUBLE_EQ(AveragePrecision({}, 0), 0.0);
}

TEST(DetectionEval, HsvFindsTheExactEllipsesOfTheNullBackEnd) {
  const std::string dir = FreshPath("detection_eval_", "ds");
  DatasetOptions o;
  o.scenario_path = kScenario;
  o.out_dir = dir;
  o.frames = 60;
  o.seed = 11;
  o.jobs = 2;
  o.backend = "null";
  o.progress = false;
  o.clean = true;
  WriteDataset(o);
  DetectionEvalOptions e;
  e.dataset_dir = dir;
  e.scenario_path = kScenario;
  e.split = "all";
  const DetectionQuality q = EvaluateDetector(e);
  EXPECT_EQ(q.frames, 60);
  EXPECT_EQ(q.detector, "hsv");
  ASSERT_EQ(q.bands.size(), 4u);  // 2-10, 10-30, 30-60, all
  const BandQuality& near = q.bands[0];
  ASSERT_GE(near.labelled, 5);
  EXPECT_GE(near.recall, 0.9);
  EXPECT_GE(near.precision, 0.9);
  EXPECT_LT(near.centre_error_px, 1.0);
  EXPECT_EQ(q.empty_false_positives, 0);  // nothing red but the balloon in the null back-end
  // The bands partition the labelled frames; no detector beats its own counts.
  EXPECT_EQ(q.bands[0].labelled + q.bands[1].labelled + q.bands[2].labelled, q.bands[3].labelled);
  for (const BandQuality& b : q.bands) {
    EXPECT_LE(b.true_positives, std::min(b.detections, b.labelled));
    EXPECT_LE(b.ap50, b.recall + 1e-12);
  }
  // The CLI writes the same figures, and stops with exit 2 on a folder that is not a dataset.
  const std::string json = FreshPath("detection_eval_", "q.json");
  auto r = RunCommand(ISIM_CLI, "detection " + dir + " " + kScenario + " --split all --out " + json);
  ASSERT_EQ(r.code, 0) << r.output;
  const nlohmann::json j = nlohmann::json::parse(Slurp(json));
  EXPECT_EQ(j["bands"][0]["true_positives"].get<int>(), near.true_positives);
  r = RunCommand(ISIM_CLI, "detection " + FreshPath("detection_eval_", "none") + " " + kScenario);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("frames.csv"), std::string::npos) << r.output;
  r = RunCommand(ISIM_CLI, "detection " + dir + " " + kScenario + " --bands 10,5");
  EXPECT_EQ(r.code, 2) << r.output;
}

}  // namespace
}  // namespace isim::perception
