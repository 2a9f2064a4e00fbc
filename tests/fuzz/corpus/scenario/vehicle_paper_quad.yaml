# The quadrotor of Ke et al. (EXPERIMENT / Quadcopter setup): mass, inertia, arm, rotor time
# constant and maximum thrust from the paper; the rest (rotor torque coefficient, drag) are
# this project's documented choices. Units are in the key names.
name: paper_quad
mass_kg: 1.1
inertia_kgm2: [0.0076, 0.0089, 0.0137]
arm_m: 0.20
rotor_time_constant_s: 0.03
rotor_thrust_max_N: 11.5
rotor_torque_coeff_m: 0.016          # k_m, typical for 5-6 inch propellers
drag_linear_Nspm: [0.10, 0.10, 0.15]
drag_quadratic_Ns2pm2: [0.02, 0.02, 0.04]
rot_damping_Nmspr: [0.0001, 0.0001, 0.0001]
gravity_mps2: 9.80665
collision_radius_m: 0.30             # arm + propeller
px4:
  MPC_THR_HOVER: 0.2345              # m g / (4 T_max) = 1.1 * 9.80665 / 46
  MPC_XY_VEL_MAX: 20.0               # raised above 15 m/s for interception flight
  # Horizontal velocity gains re-tuned (PX4 defaults 1.8 / 0.4 / 0.2): with the body drag above,
  # holding 15 m/s needs ~5.4 m/s^2, which the default integrator takes > 12 s to build up.
  MPC_XY_VEL_P_ACC: 2.5
  MPC_XY_VEL_I_ACC: 1.5
  MPC_XY_VEL_D_ACC: 0.2
