// Quad-X control allocation with PX4's sequential desaturation (MC_AIRMODE 0), spec section 5.
//
// Rotor order (PX4 4001_quad_x): r0 front-right CCW, r1 rear-left CCW, r2 front-left CW,
// r3 rear-right CW. Normalised mix, k = sqrt(1/2) (the spec's 0.7071):
//   u0 = T - k tx + k ty + tz,  u1 = T + k tx - k ty + tz,
//   u2 = T + k tx + k ty - tz,  u3 = T - k tx - k ty - tz.
#include <algorithm>
#include <cmath>

#include "isim/control/px4_cascade.hpp"

namespace isim::control::detail {
namespace {

using Vec4 = Eigen::Vector4d;

constexpr double kK = 0.70710678118654752440;  // sqrt(1/2), roll/pitch mix coefficient
constexpr double kMinEntry = 0.2;               // desaturation skips smaller vector entries
constexpr double kYawMargin = 0.15;             // yaw pass: upper bound raised by 15 % of range
constexpr double kAchievedTol2 = 1e-6;          // |unallocated torque|^2 below: achieved (PX4)
constexpr double kFltEpsilon = 1.1920928955078125e-07;  // FLT_EPSILON: PX4's per-axis threshold

// Columns of the mix: thrust, roll, pitch, yaw.
const Vec4 kThrustCol(1.0, 1.0, 1.0, 1.0);
const Vec4 kRollCol(-kK, kK, kK, -kK);
const Vec4 kPitchCol(kK, -kK, kK, -kK);
const Vec4 kYawCol(1.0, 1.0, -1.0, -1.0);

// Gain along vec that removes as much saturation as possible: k_min + k_max over the
// rotors outside [lo, hi] (PX4 computeDesaturationGain).
double DesaturationGain(const Vec4& u, const Vec4& vec, double lo, double hi) {
  double k_min = 0.0;
  double k_max = 0.0;
  for (int i = 0; i < 4; ++i) {
    if (std::abs(vec[i]) < kMinEntry) continue;
    if (u[i] < lo) {
      const double k = (lo - u[i]) / vec[i];
      k_min = std::min(k_min, k);
      k_max = std::max(k_max, k);
    }
    if (u[i] > hi) {
      const double k = (hi - u[i]) / vec[i];
      k_min = std::min(k_min, k);
      k_max = std::max(k_max, k);
    }
  }
  return k_min + k_max;
}

// One desaturation step along vec: a full-gain pass, then a half-gain pass for what remains.
// reduce_only (thrust): never move along +vec, i.e. never add thrust.
void Desaturate(Vec4* u, const Vec4& vec, double lo, double hi, bool reduce_only) {
  // Nothing outside [lo, hi]: both passes' gains are 0 (the common case in flight).
  if (u->minCoeff() >= lo && u->maxCoeff() <= hi) return;
  for (double scale : {1.0, 0.5}) {
    const double gain = scale * DesaturationGain(*u, vec, lo, hi);
    if (reduce_only && gain > 0.0) return;
    *u += gain * vec;
  }
}

double Finite(double x) { return std::isfinite(x) ? x : 0.0; }

}  // namespace

Eigen::Matrix4d QuadXMixMatrix() {
  Eigen::Matrix4d m;
  m.col(0) = kThrustCol;
  m.col(1) = kRollCol;
  m.col(2) = kPitchCol;
  m.col(3) = kYawCol;
  return m;
}

Eigen::Vector4d QuadXAchieved(const std::array<double, 4>& u) {
  // The columns are orthogonal, so the inverse is the transpose scaled per column.
  const Vec4 uv(u[0], u[1], u[2], u[3]);
  return Eigen::Vector4d(kThrustCol.dot(uv) / 4.0, kRollCol.dot(uv) / (4.0 * kK * kK),
                         kPitchCol.dot(uv) / (4.0 * kK * kK), kYawCol.dot(uv) / 4.0);
}

MixerOutput MixQuadX(double thrust_norm, const Eigen::Vector3d& torque_norm) {
  const double t = Finite(thrust_norm);
  const double tx = Finite(torque_norm.x());
  const double ty = Finite(torque_norm.y());
  const double tz = Finite(torque_norm.z());

  // Roll, pitch and thrust first; then make room by cutting thrust, then roll, then pitch.
  Vec4 u = t * kThrustCol + tx * kRollCol + ty * kPitchCol;
  Desaturate(&u, kThrustCol, 0.0, 1.0, /*reduce_only=*/true);
  Desaturate(&u, kRollCol, 0.0, 1.0, false);
  Desaturate(&u, kPitchCol, 0.0, 1.0, false);

  // Yaw last, with 15 % headroom above full thrust so yaw still acts at maximum thrust,
  // then cut thrust again for whatever yaw pushed over.
  u += tz * kYawCol;
  Desaturate(&u, kYawCol, 0.0, 1.0 + kYawMargin, false);
  Desaturate(&u, kThrustCol, 0.0, 1.0, /*reduce_only=*/true);

  // Final clip, then the saturation flags from the torque the rotors cannot deliver (PX4
  // ControlAllocator's unallocated torque read by mc_rate_control).
  MixerOutput out;
  for (int i = 0; i < 4; ++i) out.u[i] = std::clamp(u[i], 0.0, 1.0);
  const Eigen::Vector4d achieved = QuadXAchieved(out.u);
  const Eigen::Vector3d unallocated = Eigen::Vector3d(tx, ty, tz) - achieved.tail<3>();
  if (unallocated.squaredNorm() >= kAchievedTol2) {
    for (int a = 0; a < 3; ++a) {
      out.saturated_pos[a] = unallocated[a] > kFltEpsilon;
      out.saturated_neg[a] = unallocated[a] < -kFltEpsilon;
    }
  }
  return out;
}

}  // namespace isim::control::detail
