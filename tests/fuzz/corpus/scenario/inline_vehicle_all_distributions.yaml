# Hand-cut seed: inline vehicle with PX4 overrides, scripted commands, every distribution kind,
# fields of the vehicle and of the policy's params varied.
name: fuzz_seed_inline
description: inline vehicle and all campaign distribution kinds
vehicle:
  name: inline_quad
  mass_kg: 1.2
  inertia_kgm2: [0.008, 0.009, 0.014]
  arm_m: 0.2
  rotor_time_constant_s: 0.03
  rotor_thrust_max_N: 11.5
  px4: {MPC_THR_HOVER: 0.26, MPC_XY_VEL_MAX: 20.0}
controller: {MPC_XY_VEL_P_ACC: 2.0}
duration_s: 5
rates: {command_hz: 30}
initial: {position_ned_m: [0, 0, -10], attitude_rpy_deg: [0, 0, 15], rotors_at_hover: true}
target: {present: true, position_ned_m: [30, 2, -12], radius_m: 0.2}
camera: {rate_hz: 10, latency_s: 0.05}
sensor: {source: oracle, conversion: exact, oracle: {pixel_noise_px: 0.5, dropout_probability: 0.01}}
policy:
  type: ibvs
  start_s: 0.5
  forward_speed_mps: 10
  distance: {source: box_size, target_radius_m: 0.2}
  lost: {hold_s: 0.3, search_yaw_rate_degps: 20, search_forward_speed_mps: 2}
  params: {lambda: 1.5, adaptive: false}
termination: {target_lost_s: 1.5}
campaign:
  runs: 3
  seed: 18446744073709551615
  vary:
    target.position_ned_m[1]: {uniform: [-4, 4]}
    camera.latency_s: {normal: [0.05, 0.01]}
    initial.position_ned_m[2]: {choice: [-8, -10, -12]}
    target.position_ned_m[0]: {grid: [25, 35]}
    vehicle.mass_kg: {uniform: [1.0, 1.3]}
    policy.params.lambda: {choice: [0.5, 1.0, 2.0]}
