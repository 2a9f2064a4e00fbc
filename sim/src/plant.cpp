#include "isim/sim/plant.hpp"

#include <algorithm>
#include <cmath>

namespace isim::sim {

void PlantState::Pack(double* x) const {
  for (int i = 0; i < 3; ++i) {
    x[kPos + i] = p_W_m[i];
    x[kVel + i] = v_W_mps[i];
    x[kRate + i] = w_B_radps[i];
  }
  x[kQuat + 0] = q_WB.w();
  x[kQuat + 1] = q_WB.x();
  x[kQuat + 2] = q_WB.y();
  x[kQuat + 3] = q_WB.z();
  for (int i = 0; i < 4; ++i) x[kRotor + i] = rotor[i];
}

PlantState PlantState::Unpack(const double* x) {
  PlantState s;
  s.p_W_m = Eigen::Vector3d(x[kPos], x[kPos + 1], x[kPos + 2]);
  s.v_W_mps = Eigen::Vector3d(x[kVel], x[kVel + 1], x[kVel + 2]);
  s.q_WB = Eigen::Quaterniond(x[kQuat], x[kQuat + 1], x[kQuat + 2], x[kQuat + 3]);
  s.w_B_radps = Eigen::Vector3d(x[kRate], x[kRate + 1], x[kRate + 2]);
  for (int i = 0; i < 4; ++i) s.rotor[i] = x[kRotor + i];
  return s;
}

Eigen::Vector3d RotorPosition_B(const VehicleParams& p, int i) {
  static constexpr double kSign[4][2] = {{1, 1}, {-1, -1}, {1, -1}, {-1, 1}};
  const double d = p.arm_m / std::sqrt(2.0);
  return Eigen::Vector3d(kSign[i][0] * d, kSign[i][1] * d, 0.0);
}

double RotorSpin(int i) { return i < 2 ? 1.0 : -1.0; }

namespace {

// Thrust, drag and torques at a (normalised-quaternion) state; shared by Dynamics and
// ComputeWrench so the two cannot disagree.
void Forces(const VehicleParams& p, const Eigen::Quaterniond& q, const Eigen::Vector3d& v_W,
            const Eigen::Vector3d& w_B, const double* rotor, const PlantInput& in,
            Eigen::Vector3d* f_W, Eigen::Vector3d* tau_B) {
  const Eigen::Matrix3d R = q.toRotationMatrix();
  // Rotor thrusts along -z_B; moments r x F plus reaction torques about z_B.
  const double d = p.arm_m / std::sqrt(2.0);
  double T[4];
  double T_sum = 0;
  for (int i = 0; i < 4; ++i) {
    T[i] = p.rotor_thrust_max_N * rotor[i];
    T_sum += T[i];
  }
  // r_i = (sx d, sy d, 0), F = (0,0,-T): r x F = (-sy d T, sx d T, 0).
  const double tau_x = d * (-T[0] + T[1] + T[2] - T[3]);
  const double tau_y = d * (T[0] - T[1] + T[2] - T[3]);
  const double tau_z = p.rotor_torque_coeff_m * (T[0] + T[1] - T[2] - T[3]);
  // Wind-relative drag in body axes.
  const Eigen::Vector3d v_rel_B = R.transpose() * (v_W - in.wind_W_mps);
  const Eigen::Vector3d drag_B = -(p.drag_linear_Nspm.cwiseProduct(v_rel_B)) -
                                 p.drag_quadratic_Ns2pm2.cwiseProduct(v_rel_B.cwiseAbs().cwiseProduct(v_rel_B));
  *f_W = Eigen::Vector3d(0, 0, p.mass_kg * p.gravity_mps2) +
         R * (Eigen::Vector3d(0, 0, -T_sum) + drag_B);
  *tau_B = Eigen::Vector3d(tau_x, tau_y, tau_z) - p.rot_damping_Nmspr.cwiseProduct(w_B);
}

}  // namespace

void Dynamics(const VehicleParams& p, const double* x, const PlantInput& in, double* xdot) {
  const Eigen::Quaterniond q_raw(x[kQuat], x[kQuat + 1], x[kQuat + 2], x[kQuat + 3]);
  const double qn2 = q_raw.squaredNorm();
  const Eigen::Quaterniond q = q_raw.normalized();
  const Eigen::Vector3d v(x[kVel], x[kVel + 1], x[kVel + 2]);
  const Eigen::Vector3d w(x[kRate], x[kRate + 1], x[kRate + 2]);
  const double* rotor = x + kRotor;

  Eigen::Vector3d f_W, tau_B;
  Forces(p, q, v, w, rotor, in, &f_W, &tau_B);

  Eigen::Vector3d a_W = f_W / p.mass_kg;
  Eigen::Vector3d wdot =
      (tau_B - w.cross(p.inertia_kgm2.cwiseProduct(w))).cwiseQuotient(p.inertia_kgm2);
  Eigen::Vector3d pdot = v;
  Eigen::Vector3d w_used = w;
  if (in.landed) {
    // Resting on the ground: the ground cancels everything but a net upward force.
    a_W = Eigen::Vector3d(0, 0, std::min(a_W.z(), 0.0));
    pdot = Eigen::Vector3d(0, 0, std::min(v.z(), 0.0));
    wdot.setZero();
    w_used.setZero();
  }
  for (int i = 0; i < 3; ++i) {
    xdot[kPos + i] = pdot[i];
    xdot[kVel + i] = a_W[i];
    xdot[kRate + i] = wdot[i];
  }
  // qdot = 1/2 q (x) (0, w), plus lambda (1 - |q|^2) q to hold |q| = 1 without projection.
  constexpr double kNormGain = 1.0;
  const double c = kNormGain * (1.0 - qn2);
  const double qw = q_raw.w(), qx = q_raw.x(), qy = q_raw.y(), qz = q_raw.z();
  const double wx = w_used.x(), wy = w_used.y(), wz = w_used.z();
  xdot[kQuat + 0] = 0.5 * (-qx * wx - qy * wy - qz * wz) + c * qw;
  xdot[kQuat + 1] = 0.5 * (qw * wx + qy * wz - qz * wy) + c * qx;
  xdot[kQuat + 2] = 0.5 * (qw * wy - qx * wz + qz * wx) + c * qy;
  xdot[kQuat + 3] = 0.5 * (qw * wz + qx * wy - qy * wx) + c * qz;
  // First-order rotor lag towards the held command.
  for (int i = 0; i < 4; ++i)
    xdot[kRotor + i] = (in.u[i] - rotor[i]) / p.rotor_time_constant_s;
}

Wrench ComputeWrench(const VehicleParams& p, const PlantState& s, const PlantInput& in) {
  Wrench w;
  Forces(p, s.q_WB.normalized(), s.v_W_mps, s.w_B_radps, s.rotor.data(), in, &w.force_W_N,
         &w.torque_B_Nm);
  return w;
}

Eigen::Vector3d EulerRPY(const Eigen::Quaterniond& qi) {
  const Eigen::Quaterniond q = qi.normalized();
  const double w = q.w(), x = q.x(), y = q.y(), z = q.z();
  const double roll = std::atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y));
  const double pitch = std::asin(std::clamp(2 * (w * y - z * x), -1.0, 1.0));
  const double yaw = std::atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z));
  return Eigen::Vector3d(roll, pitch, yaw);
}

Eigen::Quaterniond QuatFromRPY(double roll, double pitch, double yaw) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                            Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                            Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()));
}

double TiltAngle(const Eigen::Quaterniond& q) {
  const Eigen::Vector3d zb = q.normalized() * Eigen::Vector3d::UnitZ();
  return std::acos(std::clamp(zb.z(), -1.0, 1.0));
}

}  // namespace isim::sim
