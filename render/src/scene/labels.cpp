#include "isim/render/labels.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "isim/base/errors.hpp"

namespace isim::render {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Smallest root s > 0 of a s² + b s + c = 0 for which accept(s) holds; +inf if none.
template <class Accept>
double SmallestPositiveRoot(double a, double b, double c, Accept accept) {
  if (std::abs(a) < 1e-15) {
    if (std::abs(b) < 1e-15) return kInf;
    const double s = -c / b;
    return s > 0.0 && accept(s) ? s : kInf;
  }
  const double disc = b * b - 4.0 * a * c;
  if (disc < 0.0) return kInf;
  const double q = std::sqrt(disc);
  double s0 = (-b - q) / (2.0 * a), s1 = (-b + q) / (2.0 * a);
  if (s0 > s1) std::swap(s0, s1);
  if (s0 > 0.0 && accept(s0)) return s0;
  if (s1 > 0.0 && accept(s1)) return s1;
  return kInf;
}

double RaySphere(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& c,
                 double r) {
  const Eigen::Vector3d oc = o - c;
  return SmallestPositiveRoot(1.0, 2.0 * oc.dot(d), oc.squaredNorm() - r * r,
                              [](double) { return true; });
}

// Disc of radius r in the horizontal plane z = z_plane, centred on (cx, cy).
double RayHorizontalDisc(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double cx, double cy,
                         double z_plane, double r) {
  if (std::abs(d.z()) < 1e-15) return kInf;
  const double s = (z_plane - o.z()) / d.z();
  if (!(s > 0.0)) return kInf;
  const double x = o.x() + s * d.x() - cx, y = o.y() + s * d.y() - cy;
  return x * x + y * y <= r * r ? s : kInf;
}

// Vertical cylinder of radius r over NED z in [z_top, z_bottom] (z_top < z_bottom), with its top
// cap.
double RayVerticalCylinder(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double cx, double cy,
                           double z_top, double z_bottom, double r) {
  const double ox = o.x() - cx, oy = o.y() - cy;
  const double side = SmallestPositiveRoot(
      d.x() * d.x() + d.y() * d.y(), 2.0 * (ox * d.x() + oy * d.y()), ox * ox + oy * oy - r * r,
      [&](double s) {
        const double z = o.z() + s * d.z();
        return z >= z_top && z <= z_bottom;
      });
  return std::min(side, RayHorizontalDisc(o, d, cx, cy, z_top, r));
}

// Axis-aligned box [lo, hi] (slab method): the first positive entry; from inside, the exit (the
// renderer draws the faces from both sides, so a camera inside sees the walls); else kInf.
double RayBox(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& lo,
              const Eigen::Vector3d& hi) {
  double t0 = -kInf, t1 = kInf;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(d(k)) < 1e-15) {
      if (o(k) < lo(k) || o(k) > hi(k)) return kInf;
      continue;
    }
    double a = (lo(k) - o(k)) / d(k), b = (hi(k) - o(k)) / d(k);
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
  }
  if (!(t0 <= t1) || !(t1 > 0.0)) return kInf;
  return t0 > 0.0 ? t0 : t1;
}

// Upright cone: base radius R at z_base, apex at z_apex < z_base (NED: the apex is higher), with
// its base disc.
double RayCone(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double cx, double cy,
               double z_base, double z_apex, double R) {
  const double k = R / (z_base - z_apex);
  const double ox = o.x() - cx, oy = o.y() - cy, oz = o.z() - z_apex;
  // ρ² = k² (z - z_apex)² on the lateral surface, z in [z_apex, z_base].
  const double a = d.x() * d.x() + d.y() * d.y() - k * k * d.z() * d.z();
  const double b = 2.0 * (ox * d.x() + oy * d.y() - k * k * oz * d.z());
  const double c = ox * ox + oy * oy - k * k * oz * oz;
  const double side = SmallestPositiveRoot(a, b, c, [&](double s) {
    const double z = o.z() + s * d.z();
    return z >= z_apex && z <= z_base;
  });
  return std::min(side, RayHorizontalDisc(o, d, cx, cy, z_base, R));
}

// Axis-aligned ellipsoid of semi-axes h about c: the unit sphere in coordinates scaled by 1/h
// (the ray's parameter is unchanged by the scaling).
double RayEllipsoid(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& c,
                    const Eigen::Vector3d& h) {
  const Eigen::Vector3d os = (o - c).cwiseQuotient(h), ds = d.cwiseQuotient(h);
  return SmallestPositiveRoot(ds.squaredNorm(), 2.0 * os.dot(ds), os.squaredNorm() - 1.0,
                              [](double) { return true; });
}

// Finite cylinder of radius r about the segment a-b (its side only: a wire's pieces meet end to
// end); kInf if missed.
double RaySegmentCylinder(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& a,
                          const Eigen::Vector3d& b, double r) {
  const Eigen::Vector3d axis = b - a;
  const double len = axis.norm();
  if (!(len > 0.0)) return kInf;
  const Eigen::Vector3d e = axis / len;
  // Components perpendicular to the axis: |(o - a)_perp + s d_perp|² = r².
  const Eigen::Vector3d oa = o - a;
  const Eigen::Vector3d dp = d - d.dot(e) * e, op = oa - oa.dot(e) * e;
  return SmallestPositiveRoot(dp.squaredNorm(), 2.0 * op.dot(dp), op.squaredNorm() - r * r, [&](double s) {
    const double h = (oa + s * d).dot(e);
    return h >= 0.0 && h <= len;
  });
}

}  // namespace

double FirstSceneHit(const SceneConfig& scene, const Eigen::Vector3d& o,
                     const Eigen::Vector3d& d, int* which) {
  double best = kInf;
  int hit = -1;
  auto take = [&](double s, int index) {
    if (s < best) {
      best = s;
      hit = index;
    }
  };
  const double g = scene.ground.ground_down_m;
  if (d.z() > 0.0 && o.z() < g) take((g - o.z()) / d.z(), -2);
  for (std::size_t i = 0; i < scene.distractors.size(); ++i) {
    const DistractorConfig& q = scene.distractors[i];
    const double bx = q.base_W_m.x(), by = q.base_W_m.y(), bz = q.base_W_m.z();
    const int idx = static_cast<int>(i);
    if (q.kind == "pole" || q.kind == "tree")
      take(RayVerticalCylinder(o, d, bx, by, bz - q.height_m, bz, q.radius_m), idx);
    if (q.kind == "tree")
      take(RayCone(o, d, bx, by, bz - 0.3 * q.height_m, bz - q.height_m, q.canopy_radius_m), idx);
    if (q.kind == "box") {
      const Eigen::Vector3d half(0.5 * q.size_m.x(), 0.5 * q.size_m.y(), 0.0);
      const Eigen::Vector3d top = q.base_W_m - Eigen::Vector3d(0, 0, q.height_m);
      take(RayBox(o, d, top - half, top + half + Eigen::Vector3d(0, 0, q.size_m.z())), idx);
    }
    if (q.kind == "sphere")
      take(RaySphere(o, d, q.base_W_m - Eigen::Vector3d(0, 0, q.height_m - q.radius_m), q.radius_m),
           idx);
    if (q.kind == "wire") {
      const std::vector<Eigen::Vector3d> p = WirePoints(q);
      for (std::size_t k = 0; k + 1 < p.size(); ++k) take(RaySegmentCylinder(o, d, p[k], p[k + 1], q.radius_m), idx);
    }
  }
  if (which != nullptr) *which = hit;
  return best;
}

TargetLabel LabelTarget(const Intrinsics& K, const CameraPose& pose, const SceneState& state,
                        const SceneConfig& scene, const TargetLabelConfig& config,
                        const PixelMapping& mapping) {
  if (config.max_samples_per_axis < 4)
    throw InputError("target label: max_samples_per_axis must be >= 4");
  if (!(config.min_visible_fraction >= 0.0 && config.min_visible_fraction <= 1.0))
    throw InputError("target label: min_visible_fraction must be in [0, 1]");
  TargetLabel out;
  if (!state.target_present) return out;
  out.distance_m = (state.p_WT_W - pose.p_WC_W).norm();
  const SphereImage img = ProjectSphere(K, pose, state.p_WT_W, state.target_radius_m);
  if (!img.valid) return out;
  out.in_front = true;

  // The balloon's box in output pixels: exact without a mapping, else from its mapped outline.
  Eigen::Vector4d box = img.bbox_px;
  if (!mapping.identity()) {
    box << kInf, kInf, -kInf, -kInf;
    const Eigen::Matrix2d rot =
        Eigen::Rotation2Dd(img.angle_rad).toRotationMatrix() * img.semi_axes_px.asDiagonal();
    for (int i = 0; i < 256; ++i) {
      const double a = 2.0 * M_PI * i / 256.0;
      const Eigen::Vector2d p =
          mapping.ideal_to_output(img.centre_px + rot * Eigen::Vector2d(std::cos(a), std::sin(a)));
      box.head<2>() = box.head<2>().cwiseMin(p);
      box.tail<2>() = box.tail<2>().cwiseMax(p);
    }
  }
  out.ellipse_bbox_px = box;

  // Rays through a grid of output pixels over the box.
  const double w = box(2) - box(0), h = box(3) - box(1);
  const int nu = std::clamp(static_cast<int>(std::ceil(2.0 * w)), 4, config.max_samples_per_axis);
  const int nv = std::clamp(static_cast<int>(std::ceil(2.0 * h)), 4, config.max_samples_per_axis);
  const double du = w / nu, dv = h / nv;
  const Eigen::Vector3d o = pose.p_WC_W;
  int total = 0, inside = 0, visible = 0;
  // Hidden by: distractor i, then the ground, the tether, a bird.
  std::vector<int> hidden_by(scene.distractors.size() + 3, 0);
  TetherSpan tether;
  const bool has_tether = TetherOf(scene, state, &tether);
  const std::vector<SceneMarker> birds = BirdMarkers(scene, state.t_s);
  auto hidden_by_bird = [&](const Eigen::Vector3d& dir, double s_balloon) {
    for (const SceneMarker& m : birds)
      if (RayEllipsoid(o, dir, m.centre_W_m, m.half_size_m) < s_balloon) return true;
    return false;
  };
  Eigen::Vector4d vis_box(kInf, kInf, -kInf, -kInf);
  for (int j = 0; j < nv; ++j) {
    for (int i = 0; i < nu; ++i) {
      const Eigen::Vector2d px(box(0) + (i + 0.5) * du, box(1) + (j + 0.5) * dv);
      const Eigen::Vector2d ideal = mapping.identity() ? px : mapping.output_to_ideal(px);
      const Eigen::Vector2d pn = PixelToNormalised(K, ideal);
      const Eigen::Vector3d dir = (pose.R_WC * Eigen::Vector3d(pn.x(), pn.y(), 1.0)).normalized();
      const double s_balloon = RaySphere(o, dir, state.p_WT_W, state.target_radius_m);
      if (!std::isfinite(s_balloon)) continue;
      ++total;
      if (!InsideImage(K, px)) continue;
      ++inside;
      int which = -1;
      if (FirstSceneHit(scene, o, dir, &which) < s_balloon) {
        ++hidden_by[which == -2 ? scene.distractors.size() : static_cast<std::size_t>(which)];
        continue;
      }
      if (has_tether && RayVerticalCylinder(o, dir, tether.ne_m.x(), tether.ne_m.y(), tether.top_m,
                                            tether.bottom_m, tether.radius_m) < s_balloon) {
        ++hidden_by[scene.distractors.size() + 1];
        continue;
      }
      if (!birds.empty() && hidden_by_bird(dir, s_balloon)) {
        ++hidden_by[scene.distractors.size() + 2];
        continue;
      }
      ++visible;
      vis_box.head<2>() = vis_box.head<2>().cwiseMin(px);
      vis_box.tail<2>() = vis_box.tail<2>().cwiseMax(px);
    }
  }
  if (total == 0) return out;
  out.in_image_fraction = static_cast<double>(inside) / total;
  out.unoccluded_fraction = inside > 0 ? static_cast<double>(visible) / inside : 0.0;
  out.visible_fraction = static_cast<double>(visible) / total;
  const auto most = std::max_element(hidden_by.begin(), hidden_by.end());
  if (*most > 0) {
    const std::size_t k = static_cast<std::size_t>(most - hidden_by.begin());
    const std::size_t n = scene.distractors.size();
    out.occluder = k == n ? -2 : k == n + 1 ? -3 : k == n + 2 ? -4 : static_cast<int>(k);
  }
  if (visible == 0 || out.visible_fraction < config.min_visible_fraction) return out;
  out.labelled = true;
  const Eigen::Vector4d image(-0.5, -0.5, K.width_px - 0.5, K.height_px - 0.5);
  if (visible == inside) {
    // Nothing hidden: the exact box, clipped to the image.
    out.bbox_px << std::max(box(0), image(0)), std::max(box(1), image(1)),
        std::min(box(2), image(2)), std::min(box(3), image(3));
  } else {
    out.bbox_px << std::max(vis_box(0) - 0.5 * du, image(0)), std::max(vis_box(1) - 0.5 * dv, image(1)),
        std::min(vis_box(2) + 0.5 * du, image(2)), std::min(vis_box(3) + 0.5 * dv, image(3));
  }
  out.centre_px = 0.5 * (out.bbox_px.head<2>() + out.bbox_px.tail<2>());
  return out;
}

}  // namespace isim::render
