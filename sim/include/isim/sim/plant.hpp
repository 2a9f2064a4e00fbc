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
constexpr int kStateSize = 17;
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

// xdot = f(params, x, input). x and xdot hold kStateSize doubles. The quaternion in x need not
// be unit: it is normalised for the rotation, and its derivative carries a term that pulls
// |q| back to 1.
void Dynamics(const VehicleParams& params, const double* x, const PlantInput& input, double* xdot);

// Force (NED) and moment (body) acting on the vehicle at state x, for tests and logging.
struct Wrench {
  Eigen::Vector3d force_W_N;
  Eigen::Vector3d torque_B_Nm;
};
Wrench ComputeWrench(const VehicleParams& params, const PlantState& s, const PlantInput& input);

// Roll, pitch, yaw (ZYX Euler, rad) of q_WB.
Eigen::Vector3d EulerRPY(const Eigen::Quaterniond& q_WB);
Eigen::Quaterniond QuatFromRPY(double roll_rad, double pitch_rad, double yaw_rad);
// Angle between body z and world z (rad).
double TiltAngle(const Eigen::Quaterniond& q_WB);

}  // namespace isim::sim
