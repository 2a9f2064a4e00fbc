// interceptsim dataset (perception/dataset.hpp): the labels against the rendered balloon itself
// (the pixels that change when the balloon is drawn: GL's depth test is the independent judge of
// occlusion), the folder's files against each other, reproducibility, bad input.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include "../support/cli_runner.hpp"
#include "isim/base/errors.hpp"
#include "isim/perception/contact_sheet.hpp"
#include "isim/perception/dataset.hpp"
#include "isim/render/renderer.hpp"
#include "isim/scenarios/scenario_file.hpp"

namespace isim::perception {
namespace {

namespace fs = std::filesystem;
using isim::testing::FreshPath;
using isim::testing::RunCommand;
using isim::testing::Slurp;

const std::string kScenario = std::string(ISIM_SOURCE_DIR) + "/scenarios/detector_dataset.yaml";

// The bounding box (continuous pixel edges) and count of the pixels where a and b differ.
struct DiffBox {
  int pixels = 0;
  Eigen::Vector4d box = Eigen::Vector4d::Zero();
};
DiffBox Difference(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat d, mask;
  cv::absdiff(a, b, d);
  cv::cvtColor(d, mask, cv::COLOR_BGR2GRAY);
  mask = mask > 0;
  DiffBox out;
  out.pixels = cv::countNonZero(mask);
  if (out.pixels == 0) return out;
  const cv::Rect r = cv::boundingRect(mask);
  out.box << r.x - 0.5, r.y - 0.5, r.x + r.width - 0.5, r.y + r.height - 0.5;
  return out;
}

// The outdoor features of docs/rendering.md, all on (they change pixels, never geometry).
void TurnOutdoorFeaturesOn(render::SceneConfig* scene) {
  scene->ground.pattern = "terrain";
  scene->sky.model = "daylight";
  scene->sky.cloud_cover = 0.4;
  scene->sky.haze_per_m = 0.003;
  scene->msaa_samples = 4;
  scene->shadows.enabled = true;
}

void CheckLabelsAgainstDrawnPixels(bool outdoor) {
  const std::vector<std::string> backends = render::AvailableGlBackends();
  if (backends.empty()) GTEST_SKIP() << "no GL back-end initialises here";
  scenarios::ScenarioFile file = scenarios::LoadScenarioFile(kScenario);
  file.scenario.dataset.occluder_probability = 0.5;  // more occluded balloons to check
  if (outdoor) file.scenario.dataset.box_fraction = 0.5;  // houses, vehicles, signs in front too
  if (outdoor) file.scenario.dataset.wire_fraction = 0.5;  // and power lines across the sight
  if (outdoor) file.scenario.dataset.birds = {0, 6};       // and birds over the approach
  render::RenderConfig rc;
  rc.backend = backends.front();
  const render::Intrinsics K = render::IntrinsicsOf(file.scenario.camera);
  int compared = 0, sized = 0, hidden = 0, partly = 0;
  for (int i = 0; i < 120; ++i) {
    DatasetFrameSpec f = SampleDatasetFrame(file.scenario, file.campaign, 7, i, 120);
    if (outdoor) TurnOutdoorFeaturesOn(&f.scene);
    const auto renderer = render::CreateRenderer(rc, file.scenario.camera, f.scene);
    const render::SceneState with = render::SceneStateOf(f.world);
    render::SceneState without = with;
    without.target_present = false;
    const render::CameraPose pose = render::StrapdownPose(file.scenario.camera, f.world.q_WB, f.world.p_WB_W);
    const DiffBox drawn = Difference(renderer->Render(with, pose), renderer->Render(without, pose));
    render::TargetLabelConfig lc;
    lc.min_visible_fraction = file.scenario.dataset.min_visible_fraction;
    const render::TargetLabel l = render::LabelTarget(K, pose, with, f.scene, lc);
    const double ellipse_area = l.in_front ? (l.ellipse_bbox_px(2) - l.ellipse_bbox_px(0)) *
                                                 (l.ellipse_bbox_px(3) - l.ellipse_bbox_px(1)) * M_PI / 4
                                           : 0.0;
    SCOPED_TRACE("frame " + std::to_string(i));
    if (l.labelled && l.visible_fraction == 1.0 && l.bbox_px(2) - l.bbox_px(0) >= 3.0) {
      // Wholly visible: the drawn pixels' box has the label's centre within 1 px and, for
      // balloons 10 px and larger, its size within 10 %.
      ASSERT_GT(drawn.pixels, 0);
      const Eigen::Vector2d c = 0.5 * (drawn.box.head<2>() + drawn.box.tail<2>());
      EXPECT_LT((c - l.centre_px).norm(), 1.0);
      const double w = l.bbox_px(2) - l.bbox_px(0), h = l.bbox_px(3) - l.bbox_px(1);
      if (w >= 10.0) {
        // With 4x MSAA the pixels the edge only partly covers change too: up to a pixel more.
        const double rim = outdoor ? 1.0 : 0.0;
        EXPECT_NEAR(drawn.box(2) - drawn.box(0), w, 0.1 * w + rim);
        EXPECT_NEAR(drawn.box(3) - drawn.box(1), h, 0.1 * h + rim);
        ++sized;
      }
      ++compared;
    } else if (l.in_front && l.in_image_fraction == 1.0 && l.unoccluded_fraction == 0.0 && ellipse_area > 20.0) {
      // Hidden behind a distractor: not labelled, and the renderer draws (almost) nothing of it.
      EXPECT_FALSE(l.labelled);
      EXPECT_LT(drawn.pixels, 0.05 * ellipse_area + 2);
      ++hidden;
    } else if (l.labelled && l.in_image_fraction == 1.0 && l.unoccluded_fraction < 0.9 && ellipse_area > 100.0) {
      // Partly hidden: the label is the visible part's box (the drawn pixels' box to ~2 px).
      EXPECT_LT((drawn.box - l.bbox_px).cwiseAbs().maxCoeff(), 2.5);
      EXPECT_NEAR(drawn.pixels, l.visible_fraction * ellipse_area, 0.15 * ellipse_area + 4);
      ++partly;
    }
  }
  EXPECT_GE(compared, 20);
  EXPECT_GE(sized, 8);
  EXPECT_GE(hidden, 2);
  EXPECT_GE(partly, 1);
}

TEST(Dataset, LabelsMatchTheBalloonTheRendererDrawsAndOccludedBalloonsAreNotLabelled) {
  CheckLabelsAgainstDrawnPixels(false);
}

// The same over terrain, daylight sky, clouds, haze, sun shadows and 4x MSAA, half the
// distractors boxes, half the frames with a power line, birds: the shadows and the haze change no
// label.
TEST(Dataset, LabelsMatchTheDrawnBalloonOnTheOutdoorScene) { CheckLabelsAgainstDrawnPixels(true); }

// Relative luminance of an 8-bit sRGB grey level.
double Luminance(int v) {
  const double c = v / 255.0;
  return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

// The contact sheet's captions read on any sky: over a white, a pale blue and a black frame, the
// caption (the pixels it changes on the sheet) shows its text against its box at a contrast of at
// least 4.5:1 (WCAG AA). White text straight on a white sky changes nothing: no caption at all.
TEST(Dataset, ContactSheetCaptionsReadOnAnySky) {
  render::TargetLabel none;  // no balloon in view: "#7 12.3 m (no label)", no box
  none.distance_m = 12.3;
  for (const cv::Scalar& sky : {cv::Scalar(255, 255, 255), cv::Scalar(250, 235, 215), cv::Scalar(0, 0, 0)}) {
    SCOPED_TRACE(::testing::PrintToString(std::vector<double>{sky[0], sky[1], sky[2]}));
    const cv::Mat sheet = ContactSheet({Thumbnail(cv::Mat(360, 640, CV_8UC3, sky), none, 7)});
    const cv::Mat bare = ContactSheet({cv::Mat(180, 320, CV_8UC3, sky)});
    ASSERT_EQ(sheet.size(), bare.size());
    cv::Mat d, changed;
    cv::absdiff(sheet, bare, d);
    cv::cvtColor(d, changed, cv::COLOR_BGR2GRAY);
    const cv::Rect caption = cv::boundingRect(changed > 0);
    ASSERT_GT(caption.area(), 0) << "the caption does not show";
    EXPECT_GE(caption.width, 80);                    // the whole text
    EXPECT_LE(caption.y + caption.height, 4 + 24);   // in the thumbnail's top corner
    // The text (the caption's brightest pixels) against its box (the caption's median).
    cv::Mat grey;
    cv::cvtColor(sheet(caption), grey, cv::COLOR_BGR2GRAY);
    std::vector<uchar> v(grey.begin<uchar>(), grey.end<uchar>());
    std::sort(v.begin(), v.end());
    const int text = v[v.size() * 97 / 100], box = v[v.size() / 2];
    const double lt = Luminance(text), lb = Luminance(box);
    const double contrast = (std::max(lt, lb) + 0.05) / (std::min(lt, lb) + 0.05);
    EXPECT_GE(contrast, 4.5) << "text grey " << text << ", box grey " << box;
  }
}

// The new world's keys (dataset.box_fraction, outdoor_fraction, haze_per_m, msaa_samples,
// shadow_fraction) draw
// after everything else: with them on, a frame keeps its pose, balloon and look, and only what
// they name changes; off (the defaults), nothing of the old draw changes.
TEST(Dataset, NewWorldKeysChangeOnlyWhatTheyName) {
  scenarios::ScenarioFile file = scenarios::LoadScenarioFile(kScenario);
  scenarios::Scenario world = file.scenario;
  world.dataset.outdoor_fraction = 1.0;
  world.dataset.haze_per_m = {0.001, 0.004};
  world.dataset.cloud_cover = {0.1, 0.5};
  world.dataset.msaa_samples = 4;
  world.dataset.shadow_fraction = 0.5;
  int shadowed = 0;
  scenarios::Scenario boxes = file.scenario;
  boxes.dataset.box_fraction = 1.0;
  boxes.dataset.reddish_fraction = 1.0;
  int box_parts = 0, red_boxes = 0, houses = 0, posts = 0;
  for (int i = 0; i < 40; ++i) {
    const DatasetFrameSpec a = SampleDatasetFrame(file.scenario, file.campaign, 3, i, 40);
    const DatasetFrameSpec b = SampleDatasetFrame(world, file.campaign, 3, i, 40);
    const DatasetFrameSpec c = SampleDatasetFrame(boxes, file.campaign, 3, i, 40);
    SCOPED_TRACE("frame " + std::to_string(i));
    // Defaults: the old world.
    EXPECT_NE(a.scene.ground.pattern, "terrain");
    EXPECT_EQ(a.scene.sky.model, "gradient");
    EXPECT_EQ(a.scene.sky.haze_per_m, 0.0);
    EXPECT_EQ(a.scene.msaa_samples, 1);
    EXPECT_FALSE(a.scene.shadows.enabled);
    for (const auto& d : a.scene.distractors) EXPECT_NE(d.kind, "box");
    // Outdoor: the same frame under the new sky and ground.
    EXPECT_EQ(b.world.p_WB_W, a.world.p_WB_W);
    EXPECT_EQ(b.world.q_WB.coeffs(), a.world.q_WB.coeffs());
    EXPECT_EQ(b.world.p_WT_W, a.world.p_WT_W);
    EXPECT_EQ(b.scene.balloon.rgb, a.scene.balloon.rgb);
    EXPECT_EQ(b.scene.distractors.size(), a.scene.distractors.size());
    EXPECT_EQ(b.exposure_gain, a.exposure_gain);
    EXPECT_EQ(b.scene.ground.pattern, "terrain");
    EXPECT_EQ(b.scene.sky.model, "daylight");
    EXPECT_GE(b.scene.sky.haze_per_m, 0.001);
    EXPECT_LE(b.scene.sky.haze_per_m, 0.004);
    EXPECT_GE(b.scene.sky.cloud_cover, 0.1);
    EXPECT_LE(b.scene.sky.cloud_cover, 0.5);
    EXPECT_EQ(b.scene.msaa_samples, 4);
    shadowed += b.scene.shadows.enabled;
    EXPECT_NO_THROW(render::ValidateSceneConfig(b.scene));
    // Boxes: the same pose and balloon (drawn before the distractors), every distractor a box
    // (or a sign's post), valid, standing on the ground; red ones in the balloon's hue band.
    EXPECT_EQ(c.world.p_WB_W, a.world.p_WB_W);
    EXPECT_EQ(c.world.p_WT_W, a.world.p_WT_W);
    EXPECT_NO_THROW(render::ValidateSceneConfig(c.scene));
    // The scenario's own distractors come first; the drawn ones follow.
    for (std::size_t k = file.scenario.scene.distractors.size(); k < c.scene.distractors.size(); ++k) {
      const auto& d = c.scene.distractors[k];
      if (static_cast<int>(k) == c.occluder) continue;
      EXPECT_TRUE(d.kind == "box" || d.kind == "pole") << d.kind;
      EXPECT_DOUBLE_EQ(d.base_W_m.z(), c.scene.ground.ground_down_m);
      if (d.kind == "pole") ++posts;
      if (d.kind != "box") continue;
      ++box_parts;
      houses += d.size_m.z() < 1.0 && d.size_m.x() > 6.0;  // a roof
      // OpenCV's HSV of the colour (float BGR in [0, 1]: H in degrees, S and V in [0, 1]).
      cv::Mat px(1, 1, CV_32FC3, cv::Scalar(d.rgb.z(), d.rgb.y(), d.rgb.x())), hsv;
      cv::cvtColor(px, hsv, cv::COLOR_BGR2HSV);
      const cv::Vec3f h = hsv.at<cv::Vec3f>(0, 0);
      if (h[1] >= 0.54 && (h[0] <= 12.1 || h[0] >= 347.9)) ++red_boxes;
    }
  }
  // Never a box around the camera (its walls would fill the frame), over many frames.
  int checked = 0;
  for (int i = 0; i < 3000; ++i) {
    const DatasetFrameSpec c = SampleDatasetFrame(boxes, file.campaign, 5, i, 3000);
    const Eigen::Vector3d p_C = c.world.p_WB_W;  // the camera sits at the body (no mount offset)
    for (const auto& d : c.scene.distractors) {
      if (d.kind != "box") continue;
      ++checked;
      EXPECT_FALSE(std::abs(p_C.x() - d.base_W_m.x()) < 0.5 * d.size_m.x() &&
                   std::abs(p_C.y() - d.base_W_m.y()) < 0.5 * d.size_m.y() &&
                   p_C.z() > d.base_W_m.z() - d.height_m)
          << "frame " << i;
    }
  }
  EXPECT_GE(shadowed, 10);  // about half of the 40
  EXPECT_LE(shadowed, 30);
  EXPECT_GE(checked, 5000);
  EXPECT_GE(box_parts, 60);
  EXPECT_GE(houses, 10);
  EXPECT_GE(posts, 10);
  EXPECT_GE(red_boxes, 40);
}

// dataset.wire_fraction, tether_fraction and birds draw last: the frame keeps its pose, balloon
// and distractors, and gains two poles with 1-3 wires between them, strung across the line of sight
// (the line's ground track crosses the camera-to-balloon track), the balloon's tether, or birds.
TEST(Dataset, PowerLinesTethersAndBirdsAreDrawnLast) {
  scenarios::ScenarioFile file = scenarios::LoadScenarioFile(kScenario);
  scenarios::Scenario lines = file.scenario;
  lines.dataset.wire_fraction = 1.0;
  lines.dataset.tether_fraction = 0.5;
  int tethered = 0, wires = 0;
  for (int i = 0; i < 40; ++i) {
    const DatasetFrameSpec a = SampleDatasetFrame(file.scenario, file.campaign, 3, i, 40);
    const DatasetFrameSpec b = SampleDatasetFrame(lines, file.campaign, 3, i, 40);
    SCOPED_TRACE("frame " + std::to_string(i));
    EXPECT_FALSE(a.scene.balloon.tether.enabled);
    EXPECT_EQ(b.world.p_WB_W, a.world.p_WB_W);
    EXPECT_EQ(b.world.p_WT_W, a.world.p_WT_W);
    EXPECT_EQ(b.scene.balloon.rgb, a.scene.balloon.rgb);
    ASSERT_GE(b.scene.distractors.size(), a.scene.distractors.size() + 3);
    for (std::size_t k = 0; k < a.scene.distractors.size(); ++k)
      EXPECT_EQ(b.scene.distractors[k].base_W_m, a.scene.distractors[k].base_W_m);
    EXPECT_NO_THROW(render::ValidateSceneConfig(b.scene));
    const auto& pole_a = b.scene.distractors[a.scene.distractors.size()];
    const auto& pole_b = b.scene.distractors[a.scene.distractors.size() + 1];
    EXPECT_EQ(pole_a.kind, "pole");
    EXPECT_EQ(pole_b.kind, "pole");
    const Eigen::Vector2d c = b.world.p_WB_W.head<2>(), t = b.world.p_WT_W.head<2>();
    const Eigen::Vector2d p = pole_a.base_W_m.head<2>(), q = pole_b.base_W_m.head<2>();
    auto side = [](const Eigen::Vector2d& o, const Eigen::Vector2d& u, const Eigen::Vector2d& x) {
      const Eigen::Vector2d d = u - o, e = x - o;
      return d.x() * e.y() - d.y() * e.x();
    };
    EXPECT_LT(side(p, q, c) * side(p, q, t), 0.0) << "camera and balloon on either side of the line";
    EXPECT_LT(side(c, t, p) * side(c, t, q), 0.0) << "the poles either side of the sight";
    for (std::size_t k = a.scene.distractors.size() + 2; k < b.scene.distractors.size(); ++k) {
      const auto& w = b.scene.distractors[k];
      EXPECT_EQ(w.kind, "wire");
      EXPECT_EQ(w.base_W_m, pole_a.base_W_m);
      EXPECT_EQ(w.end_W_m, pole_b.base_W_m);
      EXPECT_LT(w.height_m, pole_a.height_m);
      ++wires;
    }
    tethered += b.scene.balloon.tether.enabled;
  }
  // Birds: the count in range, circling over the camera-to-balloon box, at a frame time drawn for
  // them (the frame keeps its draw otherwise).
  scenarios::Scenario flock = file.scenario;
  flock.dataset.birds = {2, 5};
  int in_view_box = 0;
  for (int i = 0; i < 40; ++i) {
    const DatasetFrameSpec a = SampleDatasetFrame(file.scenario, file.campaign, 3, i, 40);
    const DatasetFrameSpec b = SampleDatasetFrame(flock, file.campaign, 3, i, 40);
    EXPECT_EQ(a.scene.birds.count, 0);
    EXPECT_EQ(a.world.t_s, 0.0);
    EXPECT_EQ(b.world.p_WB_W, a.world.p_WB_W);
    EXPECT_GE(b.scene.birds.count, 2);
    EXPECT_LE(b.scene.birds.count, 5);
    EXPECT_NO_THROW(render::ValidateSceneConfig(b.scene));
    const Eigen::Vector3d mid = 0.5 * (b.world.p_WB_W + b.world.p_WT_W);
    in_view_box += mid.x() > b.scene.birds.north_m[0] && mid.x() < b.scene.birds.north_m[1] &&
                   mid.y() > b.scene.birds.east_m[0] && mid.y() < b.scene.birds.east_m[1];
  }
  EXPECT_EQ(in_view_box, 40);
  EXPECT_GE(wires, 60);  // 1-3 a frame, 2 on average
  EXPECT_LE(wires, 100);
  EXPECT_GE(tethered, 10);
  EXPECT_LE(tethered, 30);
}

DatasetOptions Small(const std::string& out, std::uint64_t seed) {
  DatasetOptions o;
  o.scenario_path = kScenario;
  o.out_dir = out;
  o.frames = 30;
  o.seed = seed;
  o.jobs = 2;
  o.backend = "null";
  o.progress = false;
  return o;
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

TEST(Dataset, FolderIsWholeConsistentAndReproducible) {
  const std::string a = FreshPath("dataset_", "a"), b = FreshPath("dataset_", "b"), c = FreshPath("dataset_", "c");
  const DatasetSummary sa = WriteDataset(Small(a, 5));
  WriteDataset(Small(b, 5));
  WriteDataset(Small(c, 6));
  EXPECT_EQ(sa.frames, 30);
  EXPECT_EQ(sa.val, 6);  // ceil(0.2 * 30)
  EXPECT_EQ(sa.train, 24);
  // Same seed, same folder (whatever the threads); another seed, other frames.
  EXPECT_EQ(Slurp(a + "/frames.csv"), Slurp(b + "/frames.csv"));
  EXPECT_EQ(Slurp(a + "/images/train/000003.png"), Slurp(b + "/images/train/000003.png"));
  EXPECT_NE(Slurp(a + "/frames.csv"), Slurp(c + "/frames.csv"));
  for (const char* f : {"dataset.yaml", "contact_sheet.png", "scenario.resolved.yaml", "annotations_val.json"})
    EXPECT_TRUE(fs::is_regular_file(a + "/" + f)) << f;
  EXPECT_FALSE(fs::exists(a + ".partial-" + std::to_string(::getpid())));

  // Each frames.csv row agrees with its YOLO label file and its COCO annotation.
  const std::vector<std::string> rows = Lines(Slurp(a + "/frames.csv"));
  ASSERT_EQ(rows.size(), 31u);
  const nlohmann::json coco_train = nlohmann::json::parse(Slurp(a + "/annotations_train.json"));
  const nlohmann::json coco_val = nlohmann::json::parse(Slurp(a + "/annotations_val.json"));
  EXPECT_EQ(coco_train["images"].size() + coco_val["images"].size(), 30u);
  EXPECT_EQ(static_cast<int>(coco_train["annotations"].size() + coco_val["annotations"].size()), sa.labelled);
  const double W = 640, H = 360;
  for (std::size_t r = 1; r < rows.size(); ++r) {
    std::vector<std::string> c;
    std::stringstream ss(rows[r]);
    for (std::string cell; std::getline(ss, cell, ',');) c.push_back(cell);
    const std::string split = c[1], file = c[2];
    const std::string stem = fs::path(file).stem().string();
    const std::string label = Slurp(a + "/labels/" + split + "/" + stem + ".txt");
    EXPECT_TRUE(fs::is_regular_file(a + "/" + file));
    if (c[3] == "0") {
      EXPECT_TRUE(label.empty()) << file;
      continue;
    }
    int cls;
    double cx, cy, w, h;
    ASSERT_EQ(std::sscanf(label.c_str(), "%d %lf %lf %lf %lf", &cls, &cx, &cy, &w, &h), 5) << label;
    const double u0 = std::stod(c[11]), v0 = std::stod(c[12]), u1 = std::stod(c[13]), v1 = std::stod(c[14]);
    EXPECT_EQ(cls, 0);
    EXPECT_NEAR(cx * W, 0.5 * (u0 + u1) + 0.5, 1e-3);
    EXPECT_NEAR(cy * H, 0.5 * (v0 + v1) + 0.5, 1e-3);
    EXPECT_NEAR(w * W, u1 - u0, 1e-3);
    EXPECT_NEAR(h * H, v1 - v0, 1e-3);
  }
  // An existing folder is refused, not overwritten.
  EXPECT_THROW(WriteDataset(Small(a, 5)), InputError);
}

TEST(Dataset, BadInputExitsTwoAndWritesNothing) {
  const std::string out = FreshPath("dataset_", "bad");
  const std::string cli = ISIM_CLI;
  auto r = RunCommand(cli, "dataset /nonexistent.yaml --frames 2 --out " + out);
  EXPECT_EQ(r.code, 2) << r.output;
  // A misspelt dataset key is named with its file and line.
  const std::string bad = FreshPath("dataset_", "bad.yaml");
  auto with = [&](const std::string& line) {
    std::string text = Slurp(kScenario);
    text.replace(text.find("  noise: true\n"), 14, "  noise: true\n" + line + "\n");
    std::ofstream(bad) << text;
  };
  with("  distanse_m: [1, 2]");
  r = RunCommand(cli, "dataset " + bad + " --frames 2 --out " + out);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("dataset.distanse_m"), std::string::npos) << r.output;
  // A reversed range.
  with("  ambient: [0.8, 0.2]");
  r = RunCommand(cli, "dataset " + bad + " --frames 2 --out " + out);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("dataset.ambient"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
  // The new world's keys: out of range, reversed, not a sample count; file:line:col and key.
  for (const auto& [line, message] : std::vector<std::pair<std::string, std::string>>{
           {"  box_fraction: 1.5", ":22:17: key 'dataset.box_fraction': value 1.5 is out of range [0, 1]"},
           {"  shadow_fraction: 2", ":22:20: key 'dataset.shadow_fraction': value 2 is out of range [0, 1]"},
           {"  wire_fraction: -0.1", ":22:18: key 'dataset.wire_fraction': value -0.1 is out of range [0, 1]"},
           {"  tether_fraction: 3", ":22:20: key 'dataset.tether_fraction': value 3 is out of range [0, 1]"},
           {"  birds: [4, 2]", ":22:10: key 'dataset.birds': lo must not exceed hi"},
           {"  turbidity: [6, 2]", ": key 'dataset.turbidity': lo must not exceed hi"},
           {"  cloud_cover: [0, 2]", ":22:20: key 'dataset.cloud_cover[1]': value 2 is out of range [0, 1]"},
           {"  msaa_samples: 3", ": key 'dataset.msaa_samples': expected 1, 2, 4 or 8, got 3"}}) {
    with(line);
    r = RunCommand(cli, "dataset " + bad + " --frames 2 --out " + out);
    EXPECT_EQ(r.code, 2) << line << ": " << r.output;
    EXPECT_NE(r.output.find(message), std::string::npos) << line << ": " << r.output;
    EXPECT_FALSE(fs::exists(out)) << line;
  }
  r = RunCommand(cli, "dataset " + kScenario + " --frames 0 --out " + out);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace isim::perception
