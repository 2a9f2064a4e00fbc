// Quadrotor plant: 6-DOF rigid body (NED world, FRD body, quaternion attitude) with four
// first-order rotors, wind-relative drag and a flat ground. Dynamics is a pure function
// f(params, state, input) -> derivative (conventions #1); integrators live elsewhere.
#pragma once

#include <array>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "isim/sim/vehicle.hpp"

namespace isim::sim {

// Packed state layout (kStateSize doubles): p_W (3), v_W (3), q_WB (w,x,y,z), w_B (3), rotor (4).
// The first kRigidSize entries are the rigid body; the rotor states follow a held command in
// closed form (RotorResponse), so the integrators integrate the rigid body only.
constexpr int kStateSize = 17;
constexpr int kRigidSize = 13;
enum StateIndex : int { kPos = 0, kVel = 3, kQuat = 6, kRate = 10, kRotor = 13 };

struct PlantState {
  Eigen::Vector3d p_W_m = Eigen::Vector3d::Zero();     // position of body B in NED
  Eigen::Vector3d v_W_mps = Eigen::Vector3d::Zero();   // velocity in NED
  Eigen::Quaterniond q_WB = Eigen::Quaterniond::Identity();  // body -> NED
  Eigen::Vector3d w_B_radps = Eigen::Vector3d::Zero(); // body rates, FRD
  std::array<double, 4> rotor{};                       // normalised thrust state of each rotor

  void Pack(double* x) const;
  static PlantState Unpack(const double* x);
};

struct PlantInput {
  std::array<double, 4> u{};                           // rotor commands in [0, 1] (held)
  Eigen::Vector3d wind_W_mps = Eigen::Vector3d::Zero(); // air velocity in NED
  bool landed = false;                                 // resting on the ground: no motion
};

// Rotor positions in body FRD (PX4 quad-X order: front-right, rear-left, front-left,
// rear-right) and spin directions (+1 CCW seen from above).
Eigen::Vector3d RotorPosition_B(const VehicleParams& p, int i);
double RotorSpin(int i);

// The dynamics' coefficients, derived once from VehicleParams (so the right-hand side does no
// divisions or square roots of parameters per call).
struct PlantModel {
  explicit PlantModel(const VehicleParams& p);
  VehicleParams params;
  double mass_kg, inv_mass, gravity_mps2;
  double rotor_arm_m;           // arm / sqrt(2): each rotor's x and y offset (m)
  double thrust_max_N, torque_coeff_m;
  double rotor_time_constant_s;
  Eigen::Vector3d inertia_kgm2, inv_inertia, drag_linear, drag_quadratic, rot_damping;
};

// Exact response of a first-order rotor (time constant tau) to the command u held from the
// moment its state was r0: r(t0 + s) = u + (r0 - u) * exp(-s / tau); `decay` = exp(-s / tau).
inline double RotorResponse(double r0, double u, double decay) { return u + (r0 - u) * decay; }

// The rigid-body part of f: xdot (kRigidSize) of the rigid-body state x (kRigidSize) under the
// normalised rotor thrust states `rotor` (4) at that instant. The quaternion need not be unit
// (see Dynamics).
void RigidBodyDynamics(const PlantModel& m, const double* x, const double* rotor, const PlantInput& input,
                       double* xdot);

// xdot = f(params, x, input). x and xdot hold kStateSize doubles. The quaternion in x need not
// be unit: it is normalised for the rotation, and its derivative carries a term that pulls
// |q| back to 1.
// The rotor rows are the first-order lag (u - r) / tau that RotorResponse solves exactly.
void Dynamics(const VehicleParams& params, const double* x, const PlantInput& input, double* xdot);
void Dynamics(const PlantModel& model, const double* x, const PlantInput& input, double* xdot);

// Force (NED) and moment (body) acting on the vehicle at state x, for tests and logging.
struct Wrench {
  Eigen::Vector3d force_W_N;
  Eigen::Vector3d torque_B_Nm;
};
Wrench ComputeWrench(const VehicleParams& params, const PlantState& s, const PlantInput& input);

// Roll, pitch, yaw (ZYX Euler, rad) of q_WB.
Eigen::Vector3d EulerRPY(const Eigen::Quaterniond& q_WB);
Eigen::Quaterniond QuatFromRPY(double roll_rad, double pitch_rad, double yaw_rad);
// Angle between body z and world z (rad), and its cosine (no acos; q need not be unit).
double TiltAngle(const Eigen::Quaterniond& q_WB);
inline double CosTilt(const Eigen::Quaterniond& q_WB) {
  return 1.0 - 2.0 * (q_WB.x() * q_WB.x() + q_WB.y() * q_WB.y()) / q_WB.squaredNorm();
}

}  // namespace isim::sim
