// The outdoor scene features (terrain, daylight sky and clouds, haze, sun shadows, MSAA;
// docs/rendering.md) on every GL back-end that initialises here: determinism, no invalid pixels,
// unchanged labels, MSAA's partial coverage at the balloon's edge, boxes and shadows where the
// ray casts put them.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "isim/render/labels.hpp"
#include "isim/render/renderer.hpp"

namespace isim::render {
namespace {

SceneConfig Outdoor(int msaa = 4) {
  SceneConfig s;
  s.ground.pattern = "terrain";
  s.sky.model = "daylight";
  s.sky.cloud_cover = 0.4;
  s.sky.haze_per_m = 0.003;
  s.shadows.enabled = true;
  s.msaa_samples = msaa;
  return s;
}

// Assorted views: level, looking up into the clouds, down at the ground, rolled near the ground,
// from far and high, towards and away from the sun.
std::vector<CameraPose> Views(const CameraConfig& cam) {
  std::vector<CameraPose> out;
  auto add = [&](double roll, double pitch, double yaw, const Eigen::Vector3d& p) {
    out.push_back(StrapdownPose(cam, Eigen::Quaterniond(RotationFromRpy(roll, pitch, yaw)), p));
  };
  add(0.1, -0.1, 0.05, {0, 0, -10});
  add(0.0, 1.2, 0.0, {0, 0, -10});
  add(0.3, -1.3, 0.4, {5, 3, -2});
  add(1.2, 0.1, -1.0, {-30, 20, -0.5});
  add(-0.2, -0.3, 2.4, {300, -200, -120});
  add(0.0, 0.2, 135.0 * M_PI / 180.0 - 0.4, {0, 0, -10});  // the sun (azimuth 135°) in view
  return out;
}

SceneState BalloonAt(const Eigen::Vector3d& p, double r = 0.15) {
  SceneState s;
  s.p_WT_W = p;
  s.target_radius_m = r;
  return s;
}

class OutdoorBackend : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    const auto av = AvailableGlBackends();
    if (std::find(av.begin(), av.end(), GetParam()) == av.end())
      GTEST_SKIP() << GetParam() << " does not initialise here";
  }
};

bool SameBytes(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() &&
         std::memcmp(a.data, b.data, a.total() * a.elemSize()) == 0;
}

// Two renderers of the same scene draw the same bytes; another terrain seed draws other bytes.
TEST_P(OutdoorBackend, SameSeedSameFrameBytes) {
  const CameraConfig cam;
  const SceneConfig scene = Outdoor();
  SceneConfig other = scene;
  other.ground.terrain.seed = 2;
  auto a = CreateRenderer(RenderConfig{GetParam()}, cam, scene);
  auto b = CreateRenderer(RenderConfig{GetParam()}, cam, scene);
  auto c = CreateRenderer(RenderConfig{GetParam()}, cam, other);
  const SceneState s = BalloonAt({30, 1, -10.5});
  for (const CameraPose& pose : Views(cam)) {
    const cv::Mat fa = a->Render(s, pose), fb = b->Render(s, pose);
    EXPECT_TRUE(SameBytes(fa, fb));
  }
  const CameraPose level = Views(cam).front();
  EXPECT_FALSE(SameBytes(a->Render(s, level), c->Render(s, level)));
}

// scene.quality is exactly its caps: "medium" draws the bytes of the scene with msaa_samples 2 and
// a 1024-texel shadow map, "low" those of the scene without MSAA, shadows and clouds; both differ
// from "high" (this scene has 4x MSAA, shadows and clouds). The unit-level caps: DrawnScene.
TEST_P(OutdoorBackend, QualityPresetDrawsTheSceneWithItsCaps) {
  const CameraConfig cam;
  SceneConfig medium = Outdoor(), low = Outdoor();
  medium.quality = "medium";
  low.quality = "low";
  SceneConfig as_medium = Outdoor(2), as_low = Outdoor(1);
  as_medium.shadows.map_px = 1024;
  as_low.shadows.enabled = false;
  as_low.sky.cloud_cover = 0.0;
  auto high = CreateRenderer(RenderConfig{GetParam()}, cam, Outdoor());
  auto rm = CreateRenderer(RenderConfig{GetParam()}, cam, medium);
  auto rl = CreateRenderer(RenderConfig{GetParam()}, cam, low);
  auto em = CreateRenderer(RenderConfig{GetParam()}, cam, as_medium);
  auto el = CreateRenderer(RenderConfig{GetParam()}, cam, as_low);
  const SceneState s = BalloonAt({30, 1, -10.5});
  int view = 0;
  for (const CameraPose& pose : Views(cam)) {
    const cv::Mat fh = high->Render(s, pose), fm = rm->Render(s, pose), fl = rl->Render(s, pose);
    EXPECT_TRUE(SameBytes(fm, em->Render(s, pose))) << "view " << view;
    EXPECT_TRUE(SameBytes(fl, el->Render(s, pose))) << "view " << view;
    EXPECT_FALSE(SameBytes(fh, fl)) << "view " << view;
    ++view;
  }
}

TEST(OutdoorScene, DrawnSceneAppliesTheQualityCaps) {
  SceneConfig s = Outdoor(8);
  s.shadows.map_px = 4096;
  const SceneConfig high = DrawnScene(s);
  EXPECT_EQ(high.msaa_samples, 8);
  EXPECT_EQ(high.shadows.map_px, 4096);
  s.quality = "medium";
  const SceneConfig medium = DrawnScene(s);
  EXPECT_EQ(medium.msaa_samples, 2);
  EXPECT_EQ(medium.shadows.map_px, 1024);
  EXPECT_TRUE(medium.shadows.enabled);
  EXPECT_DOUBLE_EQ(medium.sky.cloud_cover, 0.4);
  EXPECT_EQ(medium.quality, "high");
  s.msaa_samples = 1;
  s.shadows.map_px = 512;
  EXPECT_EQ(DrawnScene(s).msaa_samples, 1);      // caps, not settings
  EXPECT_EQ(DrawnScene(s).shadows.map_px, 512);
  s.quality = "low";
  const SceneConfig low = DrawnScene(s);
  EXPECT_FALSE(low.shadows.enabled);
  EXPECT_DOUBLE_EQ(low.sky.cloud_cover, 0.0);
  EXPECT_EQ(low.ground.pattern, "terrain");
  EXPECT_DOUBLE_EQ(low.sky.haze_per_m, 0.003);
}

// No black (NaN or overflowed) pixels and no pixel outside the scene's colours: every view of
// the outdoor scene is lit sky, cloud or ground, nothing darker than the darkest lit material.
TEST_P(OutdoorBackend, NoBlackPixelsInAnyView) {
  const CameraConfig cam;
  auto r = CreateRenderer(RenderConfig{GetParam()}, cam, Outdoor());
  SceneState none;
  none.target_present = false;
  int view = 0;
  for (const CameraPose& pose : Views(cam)) {
    const cv::Mat f = r->Render(none, pose);
    int black = 0;
    for (int v = 0; v < f.rows; ++v)
      for (int u = 0; u < f.cols; ++u) {
        const cv::Vec3b p = f.at<cv::Vec3b>(v, u);
        if (p[0] < 8 && p[1] < 8 && p[2] < 8) ++black;
      }
    EXPECT_EQ(black, 0) << "view " << view;
    ++view;
  }
}

// The haze, sky, clouds, terrain and MSAA change pixels, not geometry: the labels are equal.
TEST(OutdoorScene, FeaturesChangeNoLabel) {
  const CameraConfig cam;
  const Intrinsics K = IntrinsicsOf(cam);
  int labelled = 0;
  for (const CameraPose& pose : Views(cam)) {
    for (const Eigen::Vector3d& rel : {Eigen::Vector3d(0, 0, 20), Eigen::Vector3d(2, -1, 45),
                                       Eigen::Vector3d(-3, 1, 8)}) {
      const SceneState s = BalloonAt(pose.p_WC_W + pose.R_WC * rel, 0.3);
      const TargetLabel off = LabelTarget(K, pose, s, SceneConfig{});
      const TargetLabel on = LabelTarget(K, pose, s, Outdoor());
      EXPECT_EQ(off.labelled, on.labelled);
      EXPECT_EQ(off.bbox_px, on.bbox_px);
      EXPECT_EQ(off.visible_fraction, on.visible_fraction);
      labelled += on.labelled;
    }
  }
  EXPECT_GE(labelled, 6);
}

// A balloon of a few pixels against the sky. Without MSAA every pixel is the background's
// colour or the balloon's (the ray-cast decides per pixel centre); with 4x MSAA its rim pixels
// are mixtures, strictly between, and the summed coverage is the analytic ellipse's area.
TEST_P(OutdoorBackend, MsaaGivesPartialCoverageAtTheBalloonEdge) {
  const CameraConfig cam;
  const Intrinsics K = IntrinsicsOf(cam);
  const CameraPose pose =
      StrapdownPose(cam, Eigen::Quaterniond(RotationFromRpy(0.0, 0.6, 0.0)), {0, 0, -10});
  for (const double dist : {25.0, 60.0}) {  // 3.8 px and 1.6 px radius
    const SceneState s = BalloonAt(pose.p_WC_W + pose.R_WC * Eigen::Vector3d(0.02, -0.03, 1).normalized() * dist);
    SceneState none = s;
    none.target_present = false;
    const SphereImage img = ProjectSphere(K, pose, s.p_WT_W, s.target_radius_m);
    ASSERT_TRUE(img.valid);
    for (const int msaa : {1, 4}) {
      SceneConfig scene;  // gradient sky behind the balloon: a smooth background
      scene.balloon.specular = 0.0;
      scene.msaa_samples = msaa;
      auto r = CreateRenderer(RenderConfig{GetParam()}, cam, scene);
      const cv::Mat with = r->Render(s, pose), without = r->Render(none, pose);
      const cv::Vec3b centre = with.at<cv::Vec3b>(int(std::lround(img.centre_px.y())),
                                                  int(std::lround(img.centre_px.x())));
      int partial = 0, changed = 0;
      double coverage = 0.0;
      for (int v = int(img.bbox_px(1)) - 2; v <= int(img.bbox_px(3)) + 2; ++v)
        for (int u = int(img.bbox_px(0)) - 2; u <= int(img.bbox_px(2)) + 2; ++u) {
          const double g = with.at<cv::Vec3b>(v, u)[1], g_bg = without.at<cv::Vec3b>(v, u)[1];
          if (g == g_bg) continue;
          ++changed;
          // The balloon's green is < 20 (rgb 0.86, 0.06, 0.05); the sky's is > 150.
          const double frac = (g_bg - g) / (g_bg - centre[1]);
          coverage += std::clamp(frac, 0.0, 1.0);
          if (g > centre[1] + 20 && g < g_bg - 20) ++partial;
        }
      SCOPED_TRACE("msaa " + std::to_string(msaa) + ", distance " + std::to_string(dist));
      ASSERT_LT(centre[1], 40);
      ASSERT_GT(changed, 0);
      if (msaa == 1) {
        EXPECT_EQ(partial, 0);
      } else {
        EXPECT_GE(partial, 4);
        EXPECT_NEAR(coverage, img.area_px2, 0.2 * img.area_px2 + 1.0);
      }
    }
  }
}

// A 320x180 camera of focal 160 px: objects tens of metres away are many pixels across.
CameraConfig SmallCamera() {
  CameraConfig cam;
  cam.width_px = 320;
  cam.height_px = 180;
  cam.focal_px = 160.0;
  return cam;
}

// How a drawn frame of unlit objects (ambient 1: each drawn in exactly its rgb) agrees with the
// labels' ray cast through each pixel centre: `hits[i]` pixels whose ray meets scene.distractors[i]
// first, `agree` pixels where the colour drawn is that of the object the ray meets (or of none),
// `rim` disagreeing pixels next to one whose ray meets something else.
struct DrawnVsCast {
  std::vector<int> hits;
  int agree = 0, rim = 0, total = 0;
};
DrawnVsCast CompareDrawnToRayCast(const cv::Mat& img, const SceneConfig& scene, const CameraPose& pose,
                                  const Intrinsics& K) {
  DrawnVsCast out;
  out.hits.assign(scene.distractors.size(), 0);
  auto cast_at = [&](int u, int v) {
    const Eigen::Vector3d ray_C((u - K.cx_px) / K.focal_px, (v - K.cy_px) / K.focal_px, 1.0);
    int which = -3;
    FirstSceneHit(scene, pose.p_WC_W, (pose.R_WC * ray_C).normalized(), &which);
    return which >= 0 ? which : -1;
  };
  for (int v = 0; v < K.height_px; ++v)
    for (int u = 0; u < K.width_px; ++u) {
      const cv::Vec3b px = img.at<cv::Vec3b>(v, u);
      int drawn = -1;
      for (std::size_t i = 0; i < scene.distractors.size() && drawn < 0; ++i) {
        const Eigen::Vector3d& c = scene.distractors[i].rgb;
        if (std::abs(px[2] - 255.0 * c.x()) <= 3 && std::abs(px[1] - 255.0 * c.y()) <= 3 &&
            std::abs(px[0] - 255.0 * c.z()) <= 3)
          drawn = static_cast<int>(i);
      }
      const int cast = cast_at(u, v);
      if (cast >= 0) ++out.hits[cast];
      ++out.total;
      if (drawn == cast) {
        ++out.agree;
        continue;
      }
      bool near_edge = false;
      for (const auto& [du, dv] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
        const int uu = std::clamp(u + du, 0, K.width_px - 1), vv = std::clamp(v + dv, 0, K.height_px - 1);
        if (cast_at(uu, vv) != cast) near_edge = true;
      }
      if (near_edge) ++out.rim;
    }
  return out;
}

// A box distractor (a red sign board and a grey van) is drawn where the labels' ray cast meets
// it: of the pixels whose centre ray hits the box, and those whose ray misses it, all but the
// one-pixel rim agree with the rendered colour.
TEST_P(OutdoorBackend, BoxIsDrawnWhereTheRayCastMeetsIt) {
  const CameraConfig cam = SmallCamera();
  const Intrinsics K = IntrinsicsOf(cam);
  SceneConfig scene;
  scene.sky.ambient = 1.0;  // unlit: every face of a box is its colour
  DistractorConfig sign;
  sign.kind = "box";
  sign.base_W_m = {30, -2, 0};
  sign.size_m = {0.3, 3.0, 2.0};
  sign.height_m = 9.0;
  sign.rgb = {0.9, 0.05, 0.05};
  DistractorConfig van = sign;
  van.base_W_m = {40, 6, 0};
  van.size_m = {4.5, 1.9, 1.6};
  van.height_m = 1.6;
  van.rgb = {0.5, 0.5, 0.5};
  scene.distractors = {sign, van};
  const CameraPose pose =
      StrapdownPose(cam, Eigen::Quaterniond(RotationFromRpy(0.0, 0.1, 0.05)), {0, 0, -6});
  auto r = CreateRenderer(RenderConfig{GetParam()}, cam, scene);
  SceneState none;
  none.target_present = false;
  const DrawnVsCast c = CompareDrawnToRayCast(r->Render(none, pose), scene, pose, K);
  EXPECT_GT(c.hits[0], 150);  // both boxes are in view and many pixels across (204 and 112)
  EXPECT_GT(c.hits[1], 80);
  EXPECT_EQ(c.agree + c.rim, c.total) << "pixels off the rim where drawing and ray cast disagree";
  EXPECT_LT(c.rim, 0.1 * (c.hits[0] + c.hits[1]));
}

// Wires (a power line sagging across the view between two poles, and a slanted stay wire) are
// drawn where the labels' ray cast meets their sixteen pieces: off the one-pixel rim, drawing and
// ray cast agree; the line's lowest pixel row is where the parabola's middle projects.
TEST_P(OutdoorBackend, WireIsDrawnWhereTheRayCastMeetsIt) {
  const CameraConfig cam = SmallCamera();
  const Intrinsics K = IntrinsicsOf(cam);
  SceneConfig scene;
  scene.sky.ambient = 1.0;
  DistractorConfig line;
  line.kind = "wire";
  line.base_W_m = {25, -20, 0};
  line.end_W_m = {25, 20, 0};
  line.height_m = 9.0;
  line.sag_m = 2.5;
  line.radius_m = 0.25;
  line.rgb = {0.1, 0.1, 0.1};
  DistractorConfig stay = line;
  stay.base_W_m = {18, 4, 0};
  stay.end_W_m = {30, 12, 0};
  stay.height_m = 5.0;
  stay.sag_m = 0.3;
  stay.rgb = {0.9, 0.9, 0.2};
  scene.distractors = {line, stay};
  const CameraPose pose =
      StrapdownPose(cam, Eigen::Quaterniond(RotationFromRpy(0.0, 0.05, 0.0)), {0, 0, -6});
  auto r = CreateRenderer(RenderConfig{GetParam()}, cam, scene);
  SceneState none;
  none.target_present = false;
  const cv::Mat img = r->Render(none, pose);
  const DrawnVsCast c = CompareDrawnToRayCast(img, scene, pose, K);
  EXPECT_GT(c.hits[0], 400);  // about 2.9 px thick across the whole width
  EXPECT_GT(c.hits[1], 100);
  EXPECT_EQ(c.agree + c.rim, c.total) << "pixels off the rim where drawing and ray cast disagree";
  EXPECT_LT(c.rim, 0.2 * (c.hits[0] + c.hits[1]));
  // The middle of the line, (25, 0, -(9 - 2.5)), projects on the image's centre column.
  const Eigen::Vector3d mid_C = pose.R_WC.transpose() * (Eigen::Vector3d(25, 0, -6.5) - pose.p_WC_W);
  const double v_mid = K.cy_px + K.focal_px * mid_C.y() / mid_C.z();
  const int u_mid = static_cast<int>(std::lround(K.cx_px + K.focal_px * mid_C.x() / mid_C.z()));
  double sum = 0.0, n = 0.0;
  for (int v = 0; v < K.height_px; ++v) {
    const cv::Vec3b px = img.at<cv::Vec3b>(v, u_mid);
    if (std::abs(px[0] - 25.5) <= 3 && std::abs(px[1] - 25.5) <= 3 && std::abs(px[2] - 25.5) <= 3) {
      sum += v;
      n += 1.0;
    }
  }
  ASSERT_GT(n, 0.0);
  EXPECT_NEAR(sum / n, v_mid, 1.0);
}

// The balloon's tether is drawn where a ray meets its vertical cylinder (radius r about the
// balloon's vertical axis, from its lowest point down to the ground) before the balloon: a
// cast written here, apart from the labels'. Off the one-pixel rim, every pixel is the tether's
// colour exactly when that cast says so, and (the rasterisation being exact but for the
// cylinder's 20 facets) few rim pixels disagree.
TEST_P(OutdoorBackend, TetherIsDrawnUnderTheBalloonToTheGround) {
  const CameraConfig cam = SmallCamera();
  const Intrinsics K = IntrinsicsOf(cam);
  SceneConfig scene;
  scene.distractors.clear();
  scene.sky.ambient = 1.0;
  scene.balloon.tether.enabled = true;
  scene.balloon.tether.radius_m = 0.08;
  scene.balloon.tether.rgb = {0.2, 0.9, 0.9};
  const SceneState s = BalloonAt({15, 0.5, -7}, 0.6);
  for (const double pitch : {-0.4, 0.3}) {  // looking down at the ground, and up from below
    const Eigen::Vector3d p_C = pitch < 0 ? Eigen::Vector3d(0, 0, -8) : Eigen::Vector3d(4, 0.4, -1);
    const CameraPose pose = StrapdownPose(cam, Eigen::Quaterniond(RotationFromRpy(0.0, pitch, 0.0)), p_C);
    const cv::Mat img = CreateRenderer(RenderConfig{GetParam()}, cam, scene)->Render(s, pose);
    auto tether_first = [&](double u, double v) {
      const Eigen::Vector3d d = (pose.R_WC * Eigen::Vector3d((u - K.cx_px) / K.focal_px, (v - K.cy_px) / K.focal_px, 1)).normalized();
      const Eigen::Vector3d o = pose.p_WC_W - s.p_WT_W;  // balloon-centred
      // Sphere: |o + t d|² = R²; cylinder: (o + t d)_xy² = r², down in [R, 7] (to the ground).
      const double R = s.target_radius_m, r = scene.balloon.tether.radius_m;
      double t_s = std::numeric_limits<double>::infinity(), t_c = t_s;
      const double bs = o.dot(d), cs = o.squaredNorm() - R * R;
      if (bs * bs - cs >= 0) t_s = -bs - std::sqrt(bs * bs - cs);
      const double a = d.head<2>().squaredNorm(), bc = o.head<2>().dot(d.head<2>()), cc = o.head<2>().squaredNorm() - r * r;
      if (a > 0 && bc * bc - a * cc >= 0) {
        const double t = (-bc - std::sqrt(bc * bc - a * cc)) / a, z = o.z() + t * d.z();
        if (t > 0 && z >= R && z <= 7.0) t_c = t;
      }
      return t_c < t_s;
    };
    int tether_px = 0, agree = 0, rim = 0, total = 0;
    for (int v = 0; v < K.height_px; ++v)
      for (int u = 0; u < K.width_px; ++u) {
        const cv::Vec3b px = img.at<cv::Vec3b>(v, u);
        const bool drawn = std::abs(px[2] - 51.0) <= 3 && std::abs(px[1] - 229.5) <= 3 && std::abs(px[0] - 229.5) <= 3;
        const bool cast = tether_first(u, v);
        tether_px += cast;
        ++total;
        if (drawn == cast) {
          ++agree;
        } else if (tether_first(u + 1, v) != cast || tether_first(u - 1, v) != cast ||
                   tether_first(u, v + 1) != cast || tether_first(u, v - 1) != cast) {
          ++rim;
        }
      }
    SCOPED_TRACE("pitch " + std::to_string(pitch) + ": " + std::to_string(tether_px) + " tether pixels, " +
                 std::to_string(rim) + " on the rim");
    EXPECT_GT(tether_px, 40);
    EXPECT_EQ(agree + rim, total);
    EXPECT_LE(rim, tether_px / 20);  // measured: 0 of 128 and of 204
  }
}

// Birds are drawn where a ray meets their ellipsoids (cast here, from BirdMarkers' shapes), at the
// frame's time: seen from above, the wing disc is drawn where the cast meets it, to within the
// facets' rim; a second later the bird has flown out of view and nothing of it is drawn.
TEST_P(OutdoorBackend, BirdsAreDrawnWhereTheirEllipsoidsAreAtTheFramesTime) {
  const CameraConfig cam = SmallCamera();
  const Intrinsics K = IntrinsicsOf(cam);
  SceneConfig scene;
  scene.distractors.clear();
  scene.sky.ambient = 1.0;
  scene.ground.pattern = "plain";
  scene.birds.count = 1;
  scene.birds.rgb = {0.9, 0.1, 0.9};
  SceneState s;
  s.target_present = false;
  const Eigen::Vector3d bird = BirdMarkers(scene, 0.0)[0].centre_W_m;
  CameraPose down;  // looking straight down from 8 m above the bird: camera x east, y south
  down.R_WC << 0, -1, 0, 1, 0, 0, 0, 0, 1;
  down.p_WC_W = bird + Eigen::Vector3d(0, 0, -8.0);
  auto r = CreateRenderer(RenderConfig{GetParam()}, cam, scene);
  for (const double t : {0.0, 1.0}) {
    s.t_s = t;
    const cv::Mat img = r->Render(s, down);
    const std::vector<SceneMarker> shapes = BirdMarkers(scene, t);
    auto cast = [&](int u, int v) {
      const Eigen::Vector3d d = (down.R_WC * Eigen::Vector3d((u - K.cx_px) / K.focal_px, (v - K.cy_px) / K.focal_px, 1)).normalized();
      for (const SceneMarker& m : shapes) {
        const Eigen::Vector3d o = (down.p_WC_W - m.centre_W_m).cwiseQuotient(m.half_size_m), e = d.cwiseQuotient(m.half_size_m);
        const double b = o.dot(e), c = o.squaredNorm() - 1.0;
        if (b * b - e.squaredNorm() * c >= 0.0 && b < 0.0) return true;
      }
      return false;
    };
    int bird_px = 0, agree = 0, rim = 0, total = 0;
    for (int v = 0; v < K.height_px; ++v)
      for (int u = 0; u < K.width_px; ++u) {
        const cv::Vec3b px = img.at<cv::Vec3b>(v, u);
        const bool drawn = std::abs(px[2] - 229.5) <= 3 && std::abs(px[1] - 25.5) <= 3 && std::abs(px[0] - 229.5) <= 3;
        const bool hit = cast(u, v);
        bird_px += hit;
        ++total;
        if (drawn == hit) {
          ++agree;
        } else if (cast(u + 1, v) != hit || cast(u - 1, v) != hit || cast(u, v + 1) != hit || cast(u, v - 1) != hit) {
          ++rim;
        }
      }
    SCOPED_TRACE("t " + std::to_string(t) + ": " + std::to_string(bird_px) + " bird pixels, " + std::to_string(rim) + " on the rim");
    if (t == 0.0) {
      EXPECT_GT(bird_px, 100);  // the wings: 0.45 m at 8 m, 9 px in radius
    } else {
      EXPECT_EQ(bird_px, 0);  // seed 1's bird has flown out of this 16 m x 9 m view (the cast says)
    }
    EXPECT_EQ(agree + rim, total);
    EXPECT_LE(rim, bird_px / 5 + 2);
  }
}

// Sun shadows on a plain field: a ground pixel is darkened to the sky light's share exactly where
// the ray from its ground point towards the sun meets a distractor (the labels' ray cast), and
// is untouched elsewhere. Judged: the ground pixels whose verdict is the same 2 map texels
// around (the map's filtered edge is a texel wide). Expected shadow colour: the lit colour times
// ambient / (ambient + (1 - ambient) sin(elevation)), the gradient sky's lighting of flat ground.
TEST_P(OutdoorBackend, ShadowFallsWhereTheSunRayMeetsAnObject) {
  const CameraConfig cam = SmallCamera();
  const Intrinsics K = IntrinsicsOf(cam);
  SceneConfig scene;
  scene.ground.pattern = "plain";
  scene.sky.sun_elevation_deg = 35.0;
  scene.sky.sun_azimuth_deg = 80.0;  // from the east: shadows fall west, across the view
  DistractorConfig house;
  house.kind = "box";
  house.base_W_m = {26, 4, 0};
  house.size_m = {3.0, 2.5, 5.0};
  house.height_m = 5.0;
  DistractorConfig pole;
  pole.base_W_m = {18, 2, 0};
  pole.radius_m = 0.3;
  pole.height_m = 7.0;
  DistractorConfig tree;
  tree.kind = "tree";
  tree.base_W_m = {34, 9, 0};
  tree.height_m = 8.0;
  tree.canopy_radius_m = 2.0;
  scene.distractors = {house, pole, tree};
  SceneConfig lit = scene;
  scene.shadows.enabled = true;
  const CameraPose pose =
      StrapdownPose(cam, Eigen::Quaterniond(RotationFromRpy(0.0, -0.35, 0.0)), {0, 0, -8});
  SceneState none;
  none.target_present = false;
  const cv::Mat on = CreateRenderer(RenderConfig{GetParam()}, cam, scene)->Render(none, pose);
  const cv::Mat off = CreateRenderer(RenderConfig{GetParam()}, cam, lit)->Render(none, pose);
  const double el = scene.sky.sun_elevation_deg * M_PI / 180.0, az = scene.sky.sun_azimuth_deg * M_PI / 180.0;
  const Eigen::Vector3d to_sun(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), -std::sin(el));
  const double a = scene.sky.ambient, direct = (1.0 - a) * std::sin(el);
  const double keep = a / (a + direct);
  const double margin = 2.0 * scene.shadows.extent_m / scene.shadows.map_px;
  auto in_shadow = [&](const Eigen::Vector3d& g) {
    int which = -3;
    FirstSceneHit(scene, g + Eigen::Vector3d(0, 0, -1e-4), to_sun, &which);
    return which >= 0;
  };
  int shadow_ok = 0, shadow_bad = 0, lit_ok = 0, lit_bad = 0;
  for (int v = 0; v < K.height_px; ++v)
    for (int u = 0; u < K.width_px; ++u) {
      const Eigen::Vector3d ray_C((u - K.cx_px) / K.focal_px, (v - K.cy_px) / K.focal_px, 1.0);
      const Eigen::Vector3d dir = (pose.R_WC * ray_C).normalized();
      int which = -3;
      const double s = FirstSceneHit(scene, pose.p_WC_W, dir, &which);
      if (which != -2) continue;  // not the ground
      const Eigen::Vector3d g = pose.p_WC_W + s * dir;
      const bool shade = in_shadow(g);
      bool clear = true;
      for (const auto& [dn, de] : {std::pair{1.0, 0.0}, {-1.0, 0.0}, {0.0, 1.0}, {0.0, -1.0}})
        clear = clear && in_shadow(g + margin * Eigen::Vector3d(dn, de, 0.0)) == shade;
      if (!clear) continue;
      const cv::Vec3b p_on = on.at<cv::Vec3b>(v, u), p_off = off.at<cv::Vec3b>(v, u);
      bool ok = true;
      for (int c = 0; c < 3; ++c)
        ok = ok && std::abs(p_on[c] - (shade ? keep : 1.0) * p_off[c]) <= (shade ? 2.5 : 0.0);
      if (shade) {
        (ok ? shadow_ok : shadow_bad)++;
      } else {
        (ok ? lit_ok : lit_bad)++;
      }
    }
  EXPECT_GT(shadow_ok, 300) << "the shadows of the house, pole and tree are in view";
  EXPECT_GT(lit_ok, 10000);
  EXPECT_EQ(shadow_bad, 0);
  EXPECT_EQ(lit_bad, 0);
}

INSTANTIATE_TEST_SUITE_P(Backends, OutdoorBackend, ::testing::Values("osmesa", "egl"),
                         [](const auto& info) { return info.param; });

}  // namespace
}  // namespace isim::render
