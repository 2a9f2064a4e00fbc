// The Bullet collision world against closed-form contact positions of spheres, vertical
// cylinders and cones swept by the vehicle sphere.
#include "isim/sim/collision_world.hpp"

#include <cmath>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

namespace isim::sim {
namespace {

constexpr double kRv = 0.30;   // vehicle radius
constexpr double kMarginTol = 2e-3;  // m: shape margin (1 mm) and Bullet's convex-cast tolerance
constexpr double kCastTol = 1e-3;    // m: sphere-sphere contact position (no margin)

// Fraction along a->b where |p| first equals R (straight line from a to b), or NaN.
double SphereEntry(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double R) {
  const Eigen::Vector3d d = b - a;
  const double A = d.squaredNorm(), B = 2 * a.dot(d), C = a.squaredNorm() - R * R;
  const double disc = B * B - 4 * A * C;
  if (disc < 0) return std::nan("");
  const double u = (-B - std::sqrt(disc)) / (2 * A);
  return (u >= 0 && u <= 1) ? u : std::nan("");
}

TEST(CollisionWorld, SphereSweepFindsTheClosedFormContact) {
  CollisionWorld w(kRv);
  w.SetTarget(0.15);
  const Eigen::Vector3d c(40, 5, -13);
  for (double lateral : {0.0, 0.2, 0.4}) {
    const Eigen::Vector3d a = c + Eigen::Vector3d(-10, lateral, 0.05), b = c + Eigen::Vector3d(10, lateral, 0.05);
    const auto hit = w.SweepTarget(a, b, c, c);
    ASSERT_TRUE(hit.has_value()) << lateral;
    EXPECT_NEAR(hit->fraction, SphereEntry(a - c, b - c, 0.45), kCastTol / 20.0) << lateral;
    EXPECT_EQ(hit->object, "target");
    EXPECT_NEAR((hit->point_W_m - c).norm(), 0.15, kCastTol);
  }
  // Just outside the sum of the radii: no contact.
  EXPECT_FALSE(w.SweepTarget(c + Eigen::Vector3d(-10, 0.451, 0), c + Eigen::Vector3d(10, 0.451, 0), c, c));
}

TEST(CollisionWorld, PassBetweenTwoSamplesIsFound) {
  // 20 m/s for 0.1 s: the vehicle is 1 m before the balloon at one end and 1 m past it at the
  // other; no sample is within reach, the sweep is.
  CollisionWorld w(kRv);
  w.SetTarget(0.15);
  const Eigen::Vector3d c(0, 0, -10);
  const Eigen::Vector3d a = c + Eigen::Vector3d(-1.0, 0.1, 0), b = c + Eigen::Vector3d(1.0, 0.1, 0);
  ASSERT_GT((a - c).norm(), 0.45);
  ASSERT_GT((b - c).norm(), 0.45);
  const auto hit = w.SweepTarget(a, b, c, c);
  ASSERT_TRUE(hit.has_value());
  EXPECT_NEAR(hit->fraction, SphereEntry(a - c, b - c, 0.45), kCastTol / 2.0);
}

TEST(CollisionWorld, MovingTargetIsSweptInRelativeMotion) {
  CollisionWorld w(kRv);
  w.SetTarget(0.15);
  // Both move +2 m in x: relative motion zero, 1 m apart -> no contact.
  EXPECT_FALSE(w.SweepTarget({0, 0, 0}, {2, 0, 0}, {1, 0, 0}, {3, 0, 0}));
  // Vehicle still, target crosses it: contact where the relative motion closes to 0.45 m.
  const auto hit = w.SweepTarget({0, 0, 0}, {0, 0, 0}, {0, -2, 0.1}, {0, 2, 0.1});
  ASSERT_TRUE(hit.has_value());
  EXPECT_NEAR(hit->fraction, SphereEntry({0, 2, -0.1}, {0, -2, -0.1}, 0.45), kCastTol / 4.0);
  // Starting in contact: fraction 0.
  const auto now = w.SweepTarget({0, 0, 0}, {0, 0, 0}, {0.3, 0, 0}, {0.3, 0, 0});
  ASSERT_TRUE(now.has_value());
  EXPECT_DOUBLE_EQ(now->fraction, 0.0);
}

TEST(CollisionWorld, VerticalCylinderSideAndTop) {
  CollisionWorld w(kRv);
  w.AddCylinder("pole", {45, 9, 0}, 0.15, 9.0);  // up to 9 m above the ground (d = -9)
  EXPECT_EQ(w.obstacle_count(), 1);
  // Side: horizontal pass at 5 m height through the axis; contact at 0.45 m from it.
  const Eigen::Vector3d a(40, 9, -5), b(50, 9, -5);
  auto hit = w.SweepObstacles(a, b);
  ASSERT_TRUE(hit.has_value());
  EXPECT_EQ(hit->object, "pole");
  EXPECT_NEAR(hit->fraction, (5.0 - 0.45) / 10.0, kMarginTol / 10.0);
  // Off to the side by 0.46 m: clear.
  EXPECT_FALSE(w.SweepObstacles({40, 9.46, -5}, {50, 9.46, -5}));
  // Over the top: the sphere's bottom 0.31 m above the top disk clears it; 0.29 m touches.
  EXPECT_FALSE(w.SweepObstacles({40, 9, -9.61}, {50, 9, -9.61}));
  EXPECT_TRUE(w.SweepObstacles({40, 9, -9.29}, {50, 9, -9.29}).has_value());
  // Descending onto the top: contact when the centre is kRv above it.
  hit = w.SweepObstacles({45, 9, -12}, {45, 9, -8});
  ASSERT_TRUE(hit.has_value());
  EXPECT_NEAR(-12 + 4 * hit->fraction, -9.0 - kRv, kMarginTol);
}

TEST(CollisionWorld, ConeSlantSurface) {
  // Apex up: base circle R = 3 at 3 m height, apex at 10 m height.
  const double R = 3.0, H = 7.0, z0 = 3.0;
  CollisionWorld w(kRv);
  w.AddCone("canopy", {58, -16, -z0}, R, H);
  for (double z : {1.0, 3.5, 6.0}) {  // height above the cone's base
    const Eigen::Vector3d a(58 - 10, -16, -(z0 + z)), b(58 + 10, -16, -(z0 + z));
    const auto hit = w.SweepObstacles(a, b);
    ASSERT_TRUE(hit.has_value()) << z;
    // In the meridian plane the slant line joins (R, 0) and (0, H): contact when the centre's
    // distance to it equals kRv.
    const double rho = (kRv * std::hypot(H, R) + R * H - z * R) / H;
    EXPECT_NEAR(10.0 - 20.0 * hit->fraction, rho, 3 * kMarginTol) << z;
  }
  // Above the apex by more than the radius: clear.
  EXPECT_FALSE(w.SweepObstacles({48, -16, -(z0 + H + 0.31)}, {68, -16, -(z0 + H + 0.31)}));
}

TEST(CollisionWorld, BoxFaceAndEdge) {
  // A 4 x 2 x 1.5 m box (N, E, vertical) centred 2 m above the ground at (60, 3).
  CollisionWorld w(kRv);
  w.AddBox("van", {60, 3, -2}, {4, 2, 1.5});
  // Head-on along north at the box's mid height: contact when the centre is kRv before the face.
  const auto face = w.SweepObstacles({50, 3, -2}, {70, 3, -2});
  ASSERT_TRUE(face.has_value());
  EXPECT_NEAR(50.0 + 20.0 * face->fraction, 58.0 - kRv, kMarginTol);
  // Along east, 0.8 kRv north of the north face: meets the north-west vertical edge (62, 2) where
  // the centre's distance to that edge line is kRv.
  const double dn = 0.8 * kRv;
  const auto edge = w.SweepObstacles({62 + dn, -5, -2}, {62 + dn, 11, -2});
  ASSERT_TRUE(edge.has_value());
  const double e = -5.0 + 16.0 * edge->fraction;
  EXPECT_NEAR(std::hypot(dn, 2.0 - e), kRv, 3 * kMarginTol);  // the west face is at e = 2
  // Over the roof with a clearance of 1.1 kRv: clear.
  EXPECT_FALSE(w.SweepObstacles({50, 3, -2.75 - 1.1 * kRv}, {70, 3, -2.75 - 1.1 * kRv}));
}

TEST(CollisionWorld, SlantedCapsuleSideAndEnd) {
  // A wire piece from (20, -3, -6) to (20, 5, -8): slanted in the east-down plane, radius 2 cm.
  CollisionWorld w(kRv);
  const Eigen::Vector3d a(20, -3, -6), b(20, 5, -8);
  w.AddCapsule("wire", a, b, 0.02);
  // Along north through the point a quarter of the way along: contact when the centre is
  // kRv + r from it (the pass is perpendicular to the segment).
  const Eigen::Vector3d q = a + 0.25 * (b - a);
  const auto hit = w.SweepObstacles(q + Eigen::Vector3d(-5, 0, 0), q + Eigen::Vector3d(5, 0, 0));
  ASSERT_TRUE(hit.has_value());
  EXPECT_EQ(hit->object, "wire");
  EXPECT_NEAR(-5.0 + 10.0 * hit->fraction, -(kRv + 0.02), kMarginTol);
  // Passing along north offset from the segment's line by 1.05 (kRv + r) perpendicular to it
  // (in the east-down plane): clear; by 0.95: contact.
  const Eigen::Vector3d e = (b - a).normalized(), side = Eigen::Vector3d::UnitX().cross(e).normalized();
  for (const double k : {1.05, 0.95}) {
    const Eigen::Vector3d p = q + k * (kRv + 0.02) * side;
    EXPECT_EQ(w.SweepObstacles(p + Eigen::Vector3d(-5, 0, 0), p + Eigen::Vector3d(5, 0, 0)).has_value(), k < 1.0) << k;
  }
  // Beyond the end b along the axis by more than kRv + r: clear; the rounded end reaches kRv + r.
  const Eigen::Vector3d past = b + 1.05 * (kRv + 0.02) * e, touch = b + 0.95 * (kRv + 0.02) * e;
  EXPECT_FALSE(w.OverlapObstacles(past).has_value());
  EXPECT_TRUE(w.OverlapObstacles(touch).has_value());
}

TEST(CollisionWorld, OverlapAtRest) {
  CollisionWorld w(kRv);
  w.AddSphere("ball", {90, 6, -3.2}, 0.8);
  EXPECT_TRUE(w.OverlapObstacles({90, 6, -2.2}).has_value());   // 1.0 m < 1.1 m
  EXPECT_FALSE(w.OverlapObstacles({90, 6, -2.0}).has_value());  // 1.2 m
  EXPECT_FALSE(w.SweepObstacles({0, 0, -10}, {1, 0, -10}).has_value());
}

}  // namespace
}  // namespace isim::sim
