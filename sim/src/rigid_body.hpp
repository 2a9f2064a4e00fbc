// The rigid-body right-hand side, inline so that the fixed-step integrator's stages compile into
// one loop body (no call, no heap). plant.cpp's RigidBodyDynamics and Dynamics are this.
#pragma once

#include <algorithm>
#include <cmath>

#include "isim/sim/plant.hpp"

namespace isim::sim::detail {

inline void RigidBody(const PlantModel& m, const double* x, const double* rotor, const PlantInput& in,
                      double* xdot) {
  const double qw = x[kQuat], qx = x[kQuat + 1], qy = x[kQuat + 2], qz = x[kQuat + 3];
  const double qn2 = qw * qw + qx * qx + qy * qy + qz * qz;
  // Rotation body -> NED of the normalised quaternion: R = I + 2 s (...) with s = 1 / |q|^2.
  const double s = 1.0 / qn2;
  const double xx = qx * qx * s, yy = qy * qy * s, zz = qz * qz * s;
  const double xy = qx * qy * s, xz = qx * qz * s, yz = qy * qz * s;
  const double wx = qw * qx * s, wy = qw * qy * s, wz = qw * qz * s;
  const double R00 = 1 - 2 * (yy + zz), R01 = 2 * (xy - wz), R02 = 2 * (xz + wy);
  const double R10 = 2 * (xy + wz), R11 = 1 - 2 * (xx + zz), R12 = 2 * (yz - wx);
  const double R20 = 2 * (xz - wy), R21 = 2 * (yz + wx), R22 = 1 - 2 * (xx + yy);

  // Rotor thrusts along -z_B; moments r x F plus the reaction torques about z_B.
  const double T0 = m.thrust_max_N * rotor[0], T1 = m.thrust_max_N * rotor[1];
  const double T2 = m.thrust_max_N * rotor[2], T3 = m.thrust_max_N * rotor[3];
  const double T_sum = T0 + T1 + T2 + T3;
  const double w0 = x[kRate], w1 = x[kRate + 1], w2 = x[kRate + 2];
  // r_i = (sx d, sy d, 0), F = (0, 0, -T): r x F = (-sy d T, sx d T, 0).
  const double tau_x = m.rotor_arm_m * (-T0 + T1 + T2 - T3) - m.rot_damping.x() * w0;
  const double tau_y = m.rotor_arm_m * (T0 - T1 + T2 - T3) - m.rot_damping.y() * w1;
  const double tau_z = m.torque_coeff_m * (T0 + T1 - T2 - T3) - m.rot_damping.z() * w2;

  // Wind-relative drag in body axes.
  const double vr0 = x[kVel] - in.wind_W_mps.x(), vr1 = x[kVel + 1] - in.wind_W_mps.y(),
               vr2 = x[kVel + 2] - in.wind_W_mps.z();
  const double vb0 = R00 * vr0 + R10 * vr1 + R20 * vr2;
  const double vb1 = R01 * vr0 + R11 * vr1 + R21 * vr2;
  const double vb2 = R02 * vr0 + R12 * vr1 + R22 * vr2;
  const double fb0 = -m.drag_linear.x() * vb0 - m.drag_quadratic.x() * std::abs(vb0) * vb0;
  const double fb1 = -m.drag_linear.y() * vb1 - m.drag_quadratic.y() * std::abs(vb1) * vb1;
  const double fb2 = -m.drag_linear.z() * vb2 - m.drag_quadratic.z() * std::abs(vb2) * vb2 - T_sum;
  double ax = (R00 * fb0 + R01 * fb1 + R02 * fb2) * m.inv_mass;
  double ay = (R10 * fb0 + R11 * fb1 + R12 * fb2) * m.inv_mass;
  double az = (R20 * fb0 + R21 * fb1 + R22 * fb2) * m.inv_mass + m.gravity_mps2;

  // Euler's equations: J wdot = tau - w x (J w).
  const double Jw0 = m.inertia_kgm2.x() * w0, Jw1 = m.inertia_kgm2.y() * w1, Jw2 = m.inertia_kgm2.z() * w2;
  double wd0 = (tau_x - (w1 * Jw2 - w2 * Jw1)) * m.inv_inertia.x();
  double wd1 = (tau_y - (w2 * Jw0 - w0 * Jw2)) * m.inv_inertia.y();
  double wd2 = (tau_z - (w0 * Jw1 - w1 * Jw0)) * m.inv_inertia.z();

  double pd0 = x[kVel], pd1 = x[kVel + 1], pd2 = x[kVel + 2];
  double u0 = w0, u1 = w1, u2 = w2;  // the rates that turn the attitude
  if (in.landed) {
    // Resting on the ground: the ground cancels everything but a net upward force.
    ax = ay = 0.0;
    az = std::min(az, 0.0);
    pd0 = pd1 = 0.0;
    pd2 = std::min(pd2, 0.0);
    wd0 = wd1 = wd2 = 0.0;
    u0 = u1 = u2 = 0.0;
  }
  xdot[kPos] = pd0;
  xdot[kPos + 1] = pd1;
  xdot[kPos + 2] = pd2;
  xdot[kVel] = ax;
  xdot[kVel + 1] = ay;
  xdot[kVel + 2] = az;
  xdot[kRate] = wd0;
  xdot[kRate + 1] = wd1;
  xdot[kRate + 2] = wd2;
  // qdot = 1/2 q (x) (0, w), plus (1 - |q|^2) q to hold |q| = 1 without projection.
  const double c = 1.0 - qn2;
  xdot[kQuat] = 0.5 * (-qx * u0 - qy * u1 - qz * u2) + c * qw;
  xdot[kQuat + 1] = 0.5 * (qw * u0 + qy * u2 - qz * u1) + c * qx;
  xdot[kQuat + 2] = 0.5 * (qw * u1 - qx * u2 + qz * u0) + c * qy;
  xdot[kQuat + 3] = 0.5 * (qw * u2 + qx * u1 - qy * u0) + c * qz;
}

}  // namespace isim::sim::detail
