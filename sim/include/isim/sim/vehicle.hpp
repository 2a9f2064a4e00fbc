// The quadrotor's physical parameters (the paper's vehicle by default). Units in the names.
#pragma once

#include <Eigen/Core>

#include "isim/base/serialize.hpp"

namespace isim::sim {

struct VehicleParams {
  double mass_kg = 1.1;
  // Principal moments of inertia about body x (forward), y (right), z (down).
  Eigen::Vector3d inertia_kgm2 = Eigen::Vector3d(0.0076, 0.0089, 0.0137);
  double arm_m = 0.20;                 // centre to rotor axis; quad X at 45 degrees
  double rotor_time_constant_s = 0.03; // first-order lag of each rotor's thrust
  double rotor_thrust_max_N = 11.5;    // per rotor at command 1.0
  double rotor_torque_coeff_m = 0.016; // k_m: rotor drag torque = k_m * thrust (N*m per N)
  // Body-frame aerodynamic drag on the wind-relative velocity v_rel_B:
  // F_B = -(drag_linear .* v_rel_B) - (drag_quadratic .* |v_rel_B| .* v_rel_B).
  Eigen::Vector3d drag_linear_Nspm = Eigen::Vector3d(0.10, 0.10, 0.15);
  Eigen::Vector3d drag_quadratic_Ns2pm2 = Eigen::Vector3d(0.02, 0.02, 0.04);
  // Rotational damping torque per body rate (N*m per rad/s).
  Eigen::Vector3d rot_damping_Nmspr = Eigen::Vector3d(1e-4, 1e-4, 1e-4);
  double gravity_mps2 = 9.80665;
  double collision_radius_m = 0.30;    // sphere enclosing arms and propellers

  // Thrust command (each rotor) that balances gravity in level flight.
  double HoverCommand() const { return mass_kg * gravity_mps2 / (4.0 * rotor_thrust_max_N); }

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("mass_kg", &mass_kg, Bounds::Positive());
    a->Visit("inertia_kgm2", &inertia_kgm2, Bounds::Positive());
    a->Visit("arm_m", &arm_m, Bounds::Size());
    a->Visit("rotor_time_constant_s", &rotor_time_constant_s, Bounds::Positive());
    a->Visit("rotor_thrust_max_N", &rotor_thrust_max_N, Bounds::Positive());
    a->Visit("rotor_torque_coeff_m", &rotor_torque_coeff_m, Bounds::Closed(0.0, 1.0));
    a->Visit("drag_linear_Nspm", &drag_linear_Nspm, Bounds::NonNegative());
    a->Visit("drag_quadratic_Ns2pm2", &drag_quadratic_Ns2pm2, Bounds::NonNegative());
    a->Visit("rot_damping_Nmspr", &rot_damping_Nmspr, Bounds::NonNegative());
    a->Visit("gravity_mps2", &gravity_mps2, Bounds::NonNegative());
    a->Visit("collision_radius_m", &collision_radius_m, Bounds::Size());
  }
};

}  // namespace isim::sim
