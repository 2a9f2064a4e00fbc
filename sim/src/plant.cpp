#include "isim/sim/plant.hpp"

#include "rigid_body.hpp"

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

PlantModel::PlantModel(const VehicleParams& p)
    : params(p),
      mass_kg(p.mass_kg),
      inv_mass(1.0 / p.mass_kg),
      gravity_mps2(p.gravity_mps2),
      rotor_arm_m(p.arm_m / std::sqrt(2.0)),
      thrust_max_N(p.rotor_thrust_max_N),
      torque_coeff_m(p.rotor_torque_coeff_m),
      rotor_time_constant_s(p.rotor_time_constant_s),
      inertia_kgm2(p.inertia_kgm2),
      inv_inertia(p.inertia_kgm2.cwiseInverse()),
      drag_linear(p.drag_linear_Nspm),
      drag_quadratic(p.drag_quadratic_Ns2pm2),
      rot_damping(p.rot_damping_Nmspr) {}

void RigidBodyDynamics(const PlantModel& m, const double* x, const double* rotor, const PlantInput& in,
                       double* xdot) {
  detail::RigidBody(m, x, rotor, in, xdot);
}

void Dynamics(const PlantModel& m, const double* x, const PlantInput& in, double* xdot) {
  detail::RigidBody(m, x, x + kRotor, in, xdot);
  // First-order rotor lag towards the held command.
  for (int i = 0; i < 4; ++i) xdot[kRotor + i] = (in.u[i] - x[kRotor + i]) / m.rotor_time_constant_s;
}

void Dynamics(const VehicleParams& p, const double* x, const PlantInput& in, double* xdot) {
  Dynamics(PlantModel(p), x, in, xdot);
}

Wrench ComputeWrench(const VehicleParams& p, const PlantState& s, const PlantInput& in) {
  // The accelerations of the right-hand side times mass and inertia (gyroscopic term removed).
  const PlantModel m(p);
  double x[kStateSize], xd[kStateSize];
  s.Pack(x);
  PlantInput free = in;
  free.landed = false;
  Dynamics(m, x, free, xd);
  const Eigen::Vector3d w = s.w_B_radps;
  const Eigen::Vector3d wdot(xd[kRate], xd[kRate + 1], xd[kRate + 2]);
  Wrench out;
  out.force_W_N = p.mass_kg * Eigen::Vector3d(xd[kVel], xd[kVel + 1], xd[kVel + 2]);
  out.torque_B_Nm = p.inertia_kgm2.cwiseProduct(wdot) + w.cross(p.inertia_kgm2.cwiseProduct(w));
  return out;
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
