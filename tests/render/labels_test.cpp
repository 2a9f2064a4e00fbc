// Balloon labels (labels.hpp) against closed forms: the on-axis sphere's box, the ray casts
// against each distractor shape, occlusion by a pole in front of the balloon.
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "isim/render/labels.hpp"

namespace isim::render {
namespace {

Intrinsics K640() {
  CameraConfig c;
  c.width_px = 640;
  c.height_px = 360;
  c.focal_px = 320.0;
  return IntrinsicsOf(c);
}

// A camera at the origin looking north (camera z = north, x = east, y = down).
CameraPose LookingNorth(double down_m = -10.0) {
  CameraPose p;
  p.R_WC << 0, 0, 1, 1, 0, 0, 0, 1, 0;
  p.p_WC_W = Eigen::Vector3d(0, 0, down_m);
  return p;
}

SceneConfig Empty() {
  SceneConfig s;
  s.distractors.clear();
  return s;
}

// A distractor of `kind` with its foot at `base_W_m`, the other fields at their defaults.
DistractorConfig Distractor(const std::string& kind, const Eigen::Vector3d& base_W_m, double height_m,
                            double radius_m) {
  DistractorConfig d;
  d.kind = kind;
  d.base_W_m = base_W_m;
  d.height_m = height_m;
  d.radius_m = radius_m;
  return d;
}

SceneState Balloon(const Eigen::Vector3d& p, double r) {
  SceneState st;
  st.p_WT_W = p;
  st.target_radius_m = r;
  return st;
}

TEST(Labels, OnAxisBalloonHasTheClosedFormBox) {
  const Intrinsics K = K640();
  const double D = 20.0, r = 0.3;
  const TargetLabel l = LabelTarget(K, LookingNorth(), Balloon({D, 0, -10}, r), Empty());
  ASSERT_TRUE(l.labelled);
  // The tangent cone's half-angle is asin(r / D): the box half-width is f tan(asin(r / D)).
  const double half = K.focal_px * r / std::sqrt(D * D - r * r);
  EXPECT_NEAR(l.centre_px.x(), K.cx_px, 1e-9);
  EXPECT_NEAR(l.centre_px.y(), K.cy_px, 1e-9);
  EXPECT_NEAR(l.bbox_px(2) - l.bbox_px(0), 2 * half, 1e-9);
  EXPECT_NEAR(l.bbox_px(3) - l.bbox_px(1), 2 * half, 1e-9);
  EXPECT_DOUBLE_EQ(l.visible_fraction, 1.0);
  EXPECT_NEAR(l.distance_m, D, 1e-12);
}

TEST(Labels, BalloonCutByTheBorderIsClippedAndItsFractionIsTheAreaInside) {
  const Intrinsics K = K640();
  // Centre straight on the right image edge (u = W - 0.5): about half the disc is inside.
  const double D = 10.0, r = 0.4;
  const double east = D * (K.width_px - 0.5 - K.cx_px) / K.focal_px;
  const TargetLabel l = LabelTarget(K, LookingNorth(), Balloon({D, east, -10}, r), Empty());
  ASSERT_TRUE(l.labelled);
  EXPECT_NEAR(l.bbox_px(2), K.width_px - 0.5, 1e-9);
  EXPECT_NEAR(l.in_image_fraction, 0.5, 0.05);
  EXPECT_DOUBLE_EQ(l.unoccluded_fraction, 1.0);
}

TEST(Labels, RayCastsMeetEachShapeWhereTheGeometrySays) {
  SceneConfig s = Empty();
  s.ground.ground_down_m = 0.0;
  s.distractors = {Distractor("pole", {10, 0, 0}, 20, 0.5)};
  int which = -3;
  // Horizontal ray along north at 5 m height: the pole's near face at 9.5 m.
  EXPECT_NEAR(FirstSceneHit(s, {0, 0, -5}, {1, 0, 0}, &which), 9.5, 1e-12);
  EXPECT_EQ(which, 0);
  // Over the pole's top (20 m): nothing; straight down: the ground at 5 m.
  EXPECT_TRUE(std::isinf(FirstSceneHit(s, {0, 0, -25}, {1, 0, 0}, &which)));
  EXPECT_EQ(which, -1);
  EXPECT_NEAR(FirstSceneHit(s, {0, 0, -5}, {0, 0, 1}, &which), 5.0, 1e-12);
  EXPECT_EQ(which, -2);
  // A tree: the cone's surface at height z has radius R (h_top - z) / (0.7 h).
  DistractorConfig tree = Distractor("tree", {10, 0, 0}, 10, 0.2);
  tree.canopy_radius_m = 3.5;
  s.distractors = {tree};
  const double z = -6.0;  // 6 m up: the cone's radius there is 3.5 * (10 - 6) / 7 = 2
  EXPECT_NEAR(FirstSceneHit(s, {0, 0, z}, {1, 0, 0}, &which), 8.0, 1e-9);
  // A sphere (radius 1 resting 2 m up: centre 3 m up).
  s.distractors = {Distractor("sphere", {10, 0, 0}, 4.0, 1.0)};
  EXPECT_NEAR(FirstSceneHit(s, {0, 0, -3}, {1, 0, 0}, &which), 9.0, 1e-9);
  // A box 4 x 2 x 1.5 m (N, E, vertical) whose top is 3 m up: it spans 1.5..3 m in height.
  DistractorConfig box = Distractor("box", {10, 0, 0}, 3.0, 0.1);
  box.size_m = {4.0, 2.0, 1.5};
  s.distractors = {box};
  EXPECT_NEAR(FirstSceneHit(s, {0, 0, -2}, {1, 0, 0}, &which), 8.0, 1e-12);  // the south face
  EXPECT_EQ(which, 0);
  EXPECT_TRUE(std::isinf(FirstSceneHit(s, {0, 0, -3.1}, {1, 0, 0}, &which)));  // over its top
  EXPECT_TRUE(std::isinf(FirstSceneHit(s, {0, 0, -1.4}, {1, 0, 0}, nullptr)));  // under it
  EXPECT_TRUE(std::isinf(FirstSceneHit(s, {0, 1.1, -2}, {1, 0, 0}, nullptr)));  // east of it
  // From inside (the renderer draws the walls from both sides): the exit face, 2 m north.
  EXPECT_NEAR(FirstSceneHit(s, {10, 0, -2}, {1, 0, 0}, &which), 2.0, 1e-12);
  EXPECT_EQ(which, 0);
  // Down onto the roof from 10 m up: 7 m; diagonally (3-4-5 in the N-down plane) onto the face.
  EXPECT_NEAR(FirstSceneHit(s, {10, 0, -10}, {0, 0, 1}, &which), 7.0, 1e-12);
  EXPECT_NEAR(FirstSceneHit(s, {0, 0, -8}, Eigen::Vector3d(0.8, 0, 0.6), &which), 10.0, 1e-12);
}

TEST(Labels, APoleInFrontHidesTheBalloonOrHalfOfIt) {
  const Intrinsics K = K640();
  SceneConfig s = Empty();
  s.ground.ground_down_m = 0.0;
  const SceneState b = Balloon({20, 0, -10}, 0.3);
  // A pole wider than the balloon's cone where it stands: hidden, not labelled.
  s.distractors = {Distractor("pole", {10, 0, 0}, 15, 0.5)};
  TargetLabel l = LabelTarget(K, LookingNorth(), b, s);
  EXPECT_FALSE(l.labelled);
  EXPECT_TRUE(l.in_front);
  EXPECT_DOUBLE_EQ(l.unoccluded_fraction, 0.0);
  EXPECT_EQ(l.occluder, 0);
  // A wide pole, 5 m ahead, whose west edge touches the line of sight: every ray east of the
  // centre line enters it, so it hides the balloon's east half.
  s.distractors = {Distractor("pole", {5, 5.0, 0}, 15, 5.0)};
  l = LabelTarget(K, LookingNorth(), b, s);
  ASSERT_TRUE(l.labelled);
  EXPECT_NEAR(l.unoccluded_fraction, 0.5, 0.08);
  // The visible box is the west half: it ends at the centre column.
  EXPECT_NEAR(l.bbox_px(2), K.cx_px, 1.0);
  EXPECT_LT(l.bbox_px(2) - l.bbox_px(0), 0.6 * (l.ellipse_bbox_px(2) - l.ellipse_bbox_px(0)));
}

// A wire: each piece is a cylinder about the parabola's chord; a ray at the middle's height meets
// the middle piece (whose axis is horizontal there) r before the axis, one just under the middle
// passes below it. A horizontal wire across the line of sight hides a band of the balloon: with
// the band's half-width w (the wire's radius seen at the balloon's distance) and the balloon's
// image radius R, the hidden fraction of the disc is (2/pi)(asin(w/R) + (w/R) sqrt(1 - (w/R)^2)).
TEST(Labels, AWireIsRayCastOnItsParabolaAndHidesABandOfTheBalloon) {
  SceneConfig s = Empty();
  s.ground.ground_down_m = 0.0;
  DistractorConfig wire = Distractor("wire", {10, -20, 0}, 8.0, 0.05);
  wire.end_W_m = {10, 20, 0};
  wire.sag_m = 2.0;
  s.distractors = {wire};
  int which = -3;
  // The middle is 6 m up; the middle two pieces lie within 4 sag / 16² = 7.8 mm of it there.
  EXPECT_NEAR(FirstSceneHit(s, {0, 0, -6.0}, {1, 0, 0}, &which), 10.0 - 0.05, 2e-3);
  EXPECT_EQ(which, 0);
  EXPECT_TRUE(std::isinf(FirstSceneHit(s, {0, 0, -5.9}, {1, 0, 0}, nullptr)));
  // 10 m east (s = 0.75): height 8 - 4 * 2 * 0.75 * 0.25 = 6.5 m.
  EXPECT_NEAR(FirstSceneHit(s, {0, 10, -6.5}, {1, 0, 0}, &which), 9.95, 5e-3);
  // Straight: no sag, exactly r before the axis anywhere along it.
  s.distractors[0].sag_m = 0.0;
  EXPECT_NEAR(FirstSceneHit(s, {0, 13.0, -8.0}, {1, 0, 0}, &which), 9.95, 1e-9);

  // Band across a balloon 20 m ahead at 10 m up, by a wire 10 m ahead through the line of sight.
  const Intrinsics K = K640();
  const SceneState b = Balloon({20, 0, -10}, 1.0);  // 32 px across: 64 samples per axis
  DistractorConfig cable = Distractor("wire", {10, -30, 0}, 10.0, 0.2);
  cable.end_W_m = {10, 30, 0};
  cable.sag_m = 0.0;
  s.distractors = {cable};
  TargetLabelConfig fine;
  fine.max_samples_per_axis = 256;
  const TargetLabel l = LabelTarget(K, LookingNorth(), b, s, fine);
  ASSERT_TRUE(l.labelled);
  EXPECT_EQ(l.occluder, 0);
  const double R = std::asin(1.0 / 20.0), w = std::asin(0.2 / 10.0);  // angular radii
  const double x = w / R;
  const double hidden = 2.0 / M_PI * (std::asin(x) + x * std::sqrt(1.0 - x * x));
  EXPECT_NEAR(l.unoccluded_fraction, 1.0 - hidden, 0.02);
}

// The tether hangs from the balloon's lowest point to the ground: seen level it is below the
// balloon and hides nothing; seen from under the balloon (looking up) it crosses the balloon's
// image and hides a band of it, the tether named as the occluder (-3). Off, nothing is hidden.
TEST(Labels, TheTetherHidesPartOfTheBalloonOnlyFromBelow) {
  const Intrinsics K = K640();
  SceneConfig s = Empty();
  s.ground.ground_down_m = 0.0;
  s.balloon.tether.enabled = true;
  s.balloon.tether.radius_m = 0.05;
  const SceneState b = Balloon({20, 0, -10}, 0.5);
  TargetLabel l = LabelTarget(K, LookingNorth(), b, s);
  ASSERT_TRUE(l.labelled);
  EXPECT_DOUBLE_EQ(l.unoccluded_fraction, 1.0);
  EXPECT_EQ(l.occluder, -1);
  // Looking straight up (camera z up, x east, y north) from 2 m up, 0.6 m south of the tether.
  CameraPose up;
  up.R_WC << 0, 1, 0, 1, 0, 0, 0, 0, -1;
  up.p_WC_W = Eigen::Vector3d(19.4, 0, -2);
  l = LabelTarget(K, up, b, s);
  ASSERT_TRUE(l.labelled);
  EXPECT_EQ(l.occluder, -3);
  EXPECT_GT(l.unoccluded_fraction, 0.6);
  EXPECT_LT(l.unoccluded_fraction, 0.97);
  s.balloon.tether.enabled = false;
  l = LabelTarget(K, up, b, s);
  EXPECT_DOUBLE_EQ(l.unoccluded_fraction, 1.0);
  EXPECT_EQ(l.occluder, -1);
}

// Birds glide on horizontal circles: from three positions a second apart, the circle through
// them has a radius of 5-30 m and its centre in the configured box, the height is constant and in
// range, the speed (chord over time, corrected to the arc) 8-15 m/s. Bird i is the same whatever
// the count; another seed moves it.
TEST(Birds, GlideOnHorizontalCirclesInTheirBox) {
  SceneConfig s = Empty();
  s.ground.ground_down_m = 2.0;
  s.birds.count = 20;
  s.birds.north_m = {50, 150};
  s.birds.east_m = {-40, 10};
  s.birds.height_m = {10, 30};
  const std::vector<SceneMarker> m0 = BirdMarkers(s, 0.0), m1 = BirdMarkers(s, 1.0), m2 = BirdMarkers(s, 2.0);
  ASSERT_EQ(m0.size(), 40u);
  for (int i = 0; i < 20; ++i) {
    SCOPED_TRACE("bird " + std::to_string(i));
    const Eigen::Vector3d a = m0[2 * i].centre_W_m, b = m1[2 * i].centre_W_m, c = m2[2 * i].centre_W_m;
    EXPECT_EQ(m0[2 * i + 1].centre_W_m, a);  // the wings on the body
    EXPECT_DOUBLE_EQ(a.z(), b.z());
    EXPECT_DOUBLE_EQ(a.z(), c.z());
    EXPECT_GE(2.0 - a.z(), 10.0);
    EXPECT_LE(2.0 - a.z(), 30.0);
    // Circumcircle of a, b, c in the horizontal plane.
    const Eigen::Vector2d A = a.head<2>(), B = b.head<2>(), C = c.head<2>();
    const double ab = (A - B).norm(), bc = (B - C).norm(), ca = (C - A).norm();
    const double cross = (B - A).x() * (C - A).y() - (B - A).y() * (C - A).x();
    const double R = ab * bc * ca / (2.0 * std::abs(cross));
    EXPECT_GE(R, 5.0 - 1e-6);
    EXPECT_LE(R, 30.0 + 1e-6);
    const double d = 2.0 * cross;
    const Eigen::Vector2d centre(((A.squaredNorm()) * (B.y() - C.y()) + B.squaredNorm() * (C.y() - A.y()) + C.squaredNorm() * (A.y() - B.y())) / d,
                                 ((A.squaredNorm()) * (C.x() - B.x()) + B.squaredNorm() * (A.x() - C.x()) + C.squaredNorm() * (B.x() - A.x())) / d);
    EXPECT_GE(centre.x(), 50.0 - 1e-6);
    EXPECT_LE(centre.x(), 150.0 + 1e-6);
    EXPECT_GE(centre.y(), -40.0 - 1e-6);
    EXPECT_LE(centre.y(), 10.0 + 1e-6);
    const double speed = 2.0 * R * std::asin(std::min(1.0, ab / (2.0 * R)));  // arc of 1 s
    EXPECT_GE(speed, 8.0 - 1e-6);
    EXPECT_LE(speed, 15.0 + 1e-6);
    EXPECT_NEAR(bc, ab, 1e-9);  // constant speed
  }
  SceneConfig few = s;
  few.birds.count = 3;
  const std::vector<SceneMarker> f = BirdMarkers(few, 1.0);
  for (int k = 0; k < 6; ++k) EXPECT_EQ(f[k].centre_W_m, m1[k].centre_W_m);
  few.birds.seed = 2;
  EXPECT_NE(BirdMarkers(few, 1.0)[0].centre_W_m, m1[0].centre_W_m);
}

// A bird between a camera looking straight down and the balloon under it hides the balloon
// (occluder -4, not labelled); three seconds later it has flown on (at least 24 m) and hides
// nothing.
TEST(Labels, ABirdOverTheBalloonHidesItUntilItFliesOn) {
  const Intrinsics K = K640();
  SceneConfig s = Empty();
  s.ground.ground_down_m = 0.0;
  s.birds.count = 1;
  const Eigen::Vector3d bird = BirdMarkers(s, 0.0)[0].centre_W_m;
  SceneState b = Balloon(bird + Eigen::Vector3d(0, 0, 4.0), 0.2);
  CameraPose down;  // camera z down, x east, y south
  down.R_WC << 0, -1, 0, 1, 0, 0, 0, 0, 1;
  down.p_WC_W = bird + Eigen::Vector3d(0, 0, -15.0);
  TargetLabel l = LabelTarget(K, down, b, s);
  EXPECT_TRUE(l.in_front);
  EXPECT_FALSE(l.labelled);
  EXPECT_EQ(l.occluder, -4);
  EXPECT_DOUBLE_EQ(l.unoccluded_fraction, 0.0);
  b.t_s = 3.0;
  l = LabelTarget(K, down, b, s);
  EXPECT_TRUE(l.labelled);
  EXPECT_DOUBLE_EQ(l.unoccluded_fraction, 1.0);
}

TEST(Labels, BalloonBehindTheCameraHasNoLabel) {
  const TargetLabel l = LabelTarget(K640(), LookingNorth(), Balloon({-20, 0, -10}, 0.3), Empty());
  EXPECT_FALSE(l.in_front);
  EXPECT_FALSE(l.labelled);
}

}  // namespace
}  // namespace isim::render
