// interceptsim detection (perception/detection_eval.hpp): AP against a hand-worked ranking, the
// HSV detector on frames whose balloon is its exact ellipse (the null back-end), the frames left
// out and without a balloon as `dataset` reports them and as the labels say, bad input.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "../support/cli_runner.hpp"
#include "isim/base/errors.hpp"
#include "isim/perception/dataset.hpp"
#include "isim/perception/detection_eval.hpp"
#include "isim/render/renderer.hpp"

namespace isim::perception {
namespace {

using isim::testing::FreshPath;
using isim::testing::RunCommand;
using isim::testing::Slurp;
namespace fs = std::filesystem;

const std::string kScenario = std::string(ISIM_SOURCE_DIR) + "/scenarios/detector_dataset.yaml";

// A CSV line's comma-separated cells (no quoting in the files read here).
std::vector<std::string> Cells(const std::string& line) {
  std::vector<std::string> c;
  std::stringstream ss(line);
  for (std::string cell; std::getline(ss, cell, ',');) c.push_back(cell);
  return c;
}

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

// The frames `dataset` says it left out or wrote without a balloon are the ones `detection` leaves
// out and scores as empty, split by split, in the same words; and both are what the folder's
// labels say: no label file line and some of the balloon showing (frames.csv visible_fraction >
// 0) is left out, cut by the border when in_image_fraction <= unoccluded_fraction, hidden
// otherwise; no label and nothing showing is a frame with no balloon visible.
TEST(DetectionEval, LeftOutAndEmptyFramesAreTheDatasetsOwnAndWhatTheLabelsSay) {
  const std::string work = FreshPath("detection_eval_", "agree");
  fs::create_directories(work);
  // The shipped dataset scenario with more occluders and more balloons cut by the border.
  std::string text = Slurp(kScenario);
  text.replace(text.find("vehicle: vehicles/"), 18,
               "vehicle: " + std::string(ISIM_SOURCE_DIR) + "/scenarios/vehicles/");
  text.replace(text.find("  noise: true\n"), 14, "  noise: true\n  occluder_probability: 0.6\n  image_margin: 0.3\n");
  const std::string scenario = work + "/scenario.yaml";
  std::ofstream(scenario) << text;
  // The GL back-ends draw the distractors (occluded balloons); the null one draws none.
  const bool gl = !render::AvailableGlBackends().empty();
  const std::string dir = work + "/ds";
  auto r = RunCommand(ISIM_CLI, "dataset " + scenario + " --frames 40 --seed 2 --jobs 2 --no-progress --out " + dir +
                                    (gl ? "" : " --backend null"));
  ASSERT_EQ(r.code, 0) << r.output;
  const std::string dataset_out = r.output;

  // Expected counts from the folder itself.
  struct Counts {
    int frames = 0, labelled = 0, cut = 0, hidden = 0, none = 0, wholly_hidden = 0;
  };
  std::map<std::string, Counts> expect;
  std::ifstream csv(dir + "/frames.csv");
  std::string line;
  ASSERT_TRUE(std::getline(csv, line));
  std::map<std::string, std::size_t> col;
  {
    std::stringstream ss(line);
    std::size_t i = 0;
    for (std::string cell; std::getline(ss, cell, ',');) col[cell] = i++;
  }
  while (std::getline(csv, line)) {
    const std::vector<std::string> c = Cells(line);
    const std::string split = c[col["split"]];
    const std::string label = Slurp(dir + "/labels/" + split + "/" + fs::path(c[col["file"]]).stem().string() + ".txt");
    const double visible = std::stod(c[col["visible_fraction"]]), in_image = std::stod(c[col["in_image_fraction"]]),
                 unoccluded = std::stod(c[col["unoccluded_fraction"]]);
    for (const std::string& s : {split, std::string("all")}) {
      Counts& e = expect[s];
      ++e.frames;
      if (!label.empty()) ++e.labelled;
      else if (visible > 0.0) ++(in_image <= unoccluded ? e.cut : e.hidden);
      else {
        ++e.none;
        e.wholly_hidden += in_image > 0.0;
      }
    }
  }
  const Counts& all = expect["all"];
  ASSERT_EQ(all.frames, 40);
  // The case the old summary missed (balloons cut by the border below the threshold), and with GL
  // the ones it miscounted (partly hidden below the threshold; wholly hidden: no balloon visible).
  EXPECT_GE(all.cut, 1);
  if (gl) {
    EXPECT_GE(all.hidden, 1);
    EXPECT_GE(all.wholly_hidden, 1);
  }
  for (const std::string split : {"all", "train", "val"}) {
    const Counts& e = expect[split];
    const std::string words =
        split + ": " + std::to_string(e.frames) + (e.frames == 1 ? " frame, " : " frames, ") +
        std::to_string(e.labelled) + " with a labelled balloon, " + std::to_string(e.cut + e.hidden) +
        " left out (balloon showing below the label threshold: " + std::to_string(e.cut) + " cut by the border, " +
        std::to_string(e.hidden) + " hidden), " + std::to_string(e.none) + " with no balloon visible";
    SCOPED_TRACE(words);
    EXPECT_NE(dataset_out.find("  " + words + "\n"), std::string::npos) << dataset_out;
    const std::string json = work + "/" + split + ".json", per_frame = work + "/" + split + "_frames.csv";
    r = RunCommand(ISIM_CLI, "detection " + dir + " " + scenario + " --split " + split + " --out " + json +
                                 " --frames-csv " + per_frame);
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("\n" + words + "; false detections on the frames with no balloon visible: "),
              std::string::npos)
        << r.output;
    const nlohmann::json j = nlohmann::json::parse(Slurp(json));
    EXPECT_EQ(j["frames"].get<int>(), e.frames);
    EXPECT_EQ(j["bands"].back()["labelled"].get<int>(), e.labelled);
    EXPECT_EQ(j["ignored_frames"].get<int>(), e.cut + e.hidden);
    EXPECT_EQ(j["ignored_cut_by_border"].get<int>(), e.cut);
    EXPECT_EQ(j["ignored_hidden"].get<int>(), e.hidden);
    EXPECT_EQ(j["empty_frames"].get<int>(), e.none);
    // --frames-csv: one row per frame of the split, its view what the folder says, and the
    // figures above recounted from the rows.
    std::ifstream rows(per_frame);
    ASSERT_TRUE(std::getline(rows, line));
    EXPECT_EQ(line,
              "file,distance_m,view,detected,true_positive,confidence,iou,centre_error_px,box_u_min,box_v_min,"
              "box_u_max,box_v_max,label_u_min,label_v_min,label_u_max,label_v_max");
    std::map<std::string, int> views;
    int n = 0, tp = 0, empty_detections = 0;
    while (std::getline(rows, line)) {
      const std::vector<std::string> c = Cells(line);
      ASSERT_GE(c.size(), 7u) << line;
      ++n;
      ++views[c[2]];
      tp += c[4] == "1";
      if (c[2] == "empty") empty_detections += c[3] == "1";
      if (c[4] == "1") {
        EXPECT_GE(std::stod(c[6]), 0.5) << line;  // a true positive overlaps by IoU >= 0.5
        // ... and the IoU is that of the two boxes written beside it.
        ASSERT_EQ(c.size(), 16u) << line;
        const double w = std::min(std::stod(c[10]), std::stod(c[14])) - std::max(std::stod(c[8]), std::stod(c[12]));
        const double h = std::min(std::stod(c[11]), std::stod(c[15])) - std::max(std::stod(c[9]), std::stod(c[13]));
        const double a = (std::stod(c[10]) - std::stod(c[8])) * (std::stod(c[11]) - std::stod(c[9]));
        const double b = (std::stod(c[14]) - std::stod(c[12])) * (std::stod(c[15]) - std::stod(c[13]));
        EXPECT_NEAR(std::stod(c[6]), w * h / (a + b - w * h), 1e-6) << line;
      }
      if (c[3] == "0") {
        EXPECT_EQ(c[4], "0") << line;
      }
    }
    EXPECT_EQ(n, e.frames);
    EXPECT_EQ(views["scored"], e.labelled);
    EXPECT_EQ(views["cut_by_border"], e.cut);
    EXPECT_EQ(views["hidden"], e.hidden);
    EXPECT_EQ(views["empty"], e.none);
    EXPECT_EQ(tp, j["bands"].back()["true_positives"].get<int>());
    EXPECT_EQ(empty_detections, j["empty_false_positives"].get<int>());
  }
}

// A scenario whose sensor runs no detector (sensor.source: oracle, given or by default) is
// refused, naming the file and the key and what to give instead; nothing is written. Rendered
// sensors are evaluated, the HSV and the learned (ONNX) detector.
TEST(DetectionEval, ScenarioWithoutADetectorIsRefused) {
  const std::string work = FreshPath("detection_eval_", "oracle");
  fs::create_directories(work);
  const std::string dir = work + "/ds";
  const auto made =
      RunCommand(ISIM_CLI, "dataset " + kScenario + " --frames 6 --seed 4 --backend null --no-progress --out " + dir);
  ASSERT_EQ(made.code, 0) << made.output;
  const std::string shipped = std::string(ISIM_SOURCE_DIR) + "/scenarios/";
  const std::string bare = work + "/no_sensor.yaml";  // no sensor section: the oracle by default
  std::ofstream(bare) << "name: no_sensor\nvehicle: " << shipped << "vehicles/paper_quad.yaml\nduration_s: 1\n"
                      << "target: {present: true, position_ned_m: [40, 5, -13], radius_m: 0.15}\n";
  for (const std::string& scenario : {shipped + "paper_balloon_15ms.yaml", bare}) {
    SCOPED_TRACE(scenario);
    const std::string json = work + "/q.json";
    const auto r = RunCommand(ISIM_CLI, "detection " + dir + " " + scenario + " --split all --out " + json);
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find(scenario + ": key 'sensor.source': is 'oracle'"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("give a scenario with sensor.source: render and its sensor.detector"), std::string::npos)
        << r.output;
    EXPECT_FALSE(fs::exists(json));
    DetectionEvalOptions e;
    e.dataset_dir = dir;
    e.scenario_path = scenario;
    EXPECT_THROW(EvaluateDetector(e), InputError);
  }
  const std::pair<std::string, std::string> rendered[] = {
      {"paper_balloon_15ms_hsv.yaml", "hsv"},
      {"paper_balloon_15ms_learned.yaml", "onnx:render/models/balloon_detector.onnx"}};
  for (const auto& [name, detector] : rendered) {
    const std::string json = work + "/" + name + ".json";
    const auto r = RunCommand(ISIM_CLI, "detection " + dir + " " + shipped + name + " --split all --out " + json);
    EXPECT_EQ(r.code, 0) << r.output;
    EXPECT_EQ(nlohmann::json::parse(Slurp(json))["detector"], detector);
  }
}

}  // namespace
}  // namespace isim::perception
