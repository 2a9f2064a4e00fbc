# Resolved scenario: every default written out; vehicle from scenarios/vehicles/paper_quad.yaml
name: offset_sweep
description: grid over initial bearing, elevation and distance of a static balloon
vehicle:
  name: paper_quad
  mass_kg: 1.1
  inertia_kgm2: [0.0076, 0.0089, 0.0137]
  arm_m: 0.2
  rotor_time_constant_s: 0.03
  rotor_thrust_max_N: 11.5
  rotor_torque_coeff_m: 0.016
  drag_linear_Nspm: [0.1, 0.1, 0.15]
  drag_quadratic_Ns2pm2: [0.02, 0.02, 0.04]
  rot_damping_Nmspr: [1e-04, 1e-04, 1e-04]
  gravity_mps2: 9.80665
  collision_radius_m: 0.3
  px4:
    MPC_XY_VEL_P_ACC: 2.5
    MPC_XY_VEL_I_ACC: 1.5
    MPC_XY_VEL_D_ACC: 0.2
    MPC_Z_VEL_P_ACC: 4
    MPC_Z_VEL_I_ACC: 2
    MPC_Z_VEL_D_ACC: 0
    MPC_THR_HOVER: 0.2345
    MPC_THR_MIN: 0.12
    MPC_THR_MAX: 1
    MPC_THR_XY_MARG: 0.3
    MPC_ACC_DECOUPLE: 1
    MPC_TILTMAX_AIR: 45
    MPC_XY_VEL_MAX: 20
    MPC_Z_VEL_MAX_UP: 3
    MPC_Z_VEL_MAX_DN: 1.5
    MPC_VELD_LP: 5
    MC_ROLL_P: 4
    MC_PITCH_P: 4
    MC_YAW_P: 2.8
    MC_YAW_WEIGHT: 0.4
    MC_ROLLRATE_MAX: 220
    MC_PITCHRATE_MAX: 220
    MC_YAWRATE_MAX: 200
    MC_ROLLRATE_P: 0.15
    MC_ROLLRATE_I: 0.2
    MC_ROLLRATE_D: 0.003
    MC_ROLLRATE_FF: 0
    MC_ROLLRATE_K: 1
    MC_RR_INT_LIM: 0.3
    MC_PITCHRATE_P: 0.15
    MC_PITCHRATE_I: 0.2
    MC_PITCHRATE_D: 0.003
    MC_PITCHRATE_FF: 0
    MC_PITCHRATE_K: 1
    MC_PR_INT_LIM: 0.3
    MC_YAWRATE_P: 0.2
    MC_YAWRATE_I: 0.1
    MC_YAWRATE_D: 0
    MC_YAWRATE_FF: 0
    MC_YAWRATE_K: 1
    MC_YR_INT_LIM: 0.3
    MC_YAW_TQ_CUTOFF: 2
    IMU_GYRO_CUTOFF: 40
    IMU_DGYRO_CUTOFF: 20
duration_s: 14
rates:
  velocity_hz: 100
  attitude_hz: 200
  rate_hz: 800
  command_hz: 30
  log_hz: 100
integrator:
  type: rk4
  rk4_substeps: 1
  cvode_method: adams
  rtol: 1e-07
  atol:
    position_m: 1e-05
    velocity_mps: 1e-05
    quaternion: 1e-07
    rate_radps: 1e-06
  max_step_s: 0
  max_num_steps: 20000
  reference: false
wind:
  velocity_ned_mps: [0, 0, 0]
  gust:
    type: none
    sigma_mps: [1.5, 1.5, 0.5]
    min_frequency_hz: 0.05
    max_frequency_hz: 1
    components: 8
ground:
  enabled: true
  altitude_m: 0
  crash_speed_mps: 2
initial:
  position_ned_m: [0, 0, -10]
  velocity_ned_mps: [0, 0, 0]
  attitude_rpy_deg: [0, 0, 0]
  body_rates_degps: [0, 0, 0]
  rotors_at_hover: true
commands:
  []
target:
  present: true
  position_ned_m: [40, 0, -13]
  radius_m: 0.15
  motion:
    type: static
    velocity_ned_mps: [0, 0, 0]
    weave_axis_ned: [0, 1, 0]
    weave_amplitude_m: 2
    weave_frequency_hz: 0.3
    random_walk_accel_sigma_mps2: 1
    random_walk_step_s: 0.1
    max_speed_mps: 10
camera:
  width_px: 1280
  height_px: 720
  focal_px: 640
  principal_point_centred: true
  cx_px: 639.5
  cy_px: 359.5
  rate_hz: 10
  latency_s: 0
  mount_rpy_deg: [0, 15, 0]
  mount_offset_B_m: [0, 0, 0]
  near_m: 0.05
  far_m: 2000
sensor:
  source: oracle
  conversion: exact
  attitude_time_offset_s: 0
  keep_frames: false
  oracle:
    pixel_noise_px: 1
    dropout_probability: 0.02
    min_diameter_px: 2
  detector:
    hue_max_deg: 10
    hue_min_deg: 345
    sat_min: 0.45
    val_min: 0.18
    close_kernel_px: 3
    open_kernel_px: 1
    min_area_px2: 3
    min_axis_ratio: 0.35
    min_fill: 0.55
  render:
    backend: auto
scene:
  ground:
    pattern: field
    ground_down_m: 0
    grid_spacing_m: 10
    line_width_m: 0.12
    stripe_width_m: 5
    grass_rgb: [0.24, 0.46, 0.16]
    grass_alt_rgb: [0.3, 0.54, 0.2]
    line_rgb: [0.85, 0.87, 0.8]
  sky:
    zenith_rgb: [0.25, 0.45, 0.8]
    horizon_rgb: [0.75, 0.84, 0.92]
    fog_start_m: 250
    fog_end_m: 1500
    sun_elevation_deg: 50
    sun_azimuth_deg: 135
    ambient: 0.45
  balloon:
    rgb: [0.86, 0.06, 0.05]
    specular: 0.25
  distractors:
    - kind: tree
      base_W_m: [58, -16, 0]
      height_m: 10
      radius_m: 0.25
      canopy_radius_m: 3
      rgb: [0.16, 0.36, 0.12]
      trunk_rgb: [0.33, 0.27, 0.2]
    - kind: tree
      base_W_m: [75, 22, 0]
      height_m: 12
      radius_m: 0.3
      canopy_radius_m: 3.5
      rgb: [0.2, 0.4, 0.15]
      trunk_rgb: [0.33, 0.27, 0.2]
    - kind: pole
      base_W_m: [45, 11, 0]
      height_m: 9
      radius_m: 0.15
      canopy_radius_m: 2
      rgb: [0.62, 0.62, 0.64]
      trunk_rgb: [0.33, 0.27, 0.2]
    - kind: pole
      base_W_m: [64, -3, 0]
      height_m: 11
      radius_m: 0.18
      canopy_radius_m: 2
      rgb: [0.2, 0.32, 0.78]
      trunk_rgb: [0.33, 0.27, 0.2]
    - kind: pole
      base_W_m: [42, -11, 0]
      height_m: 12
      radius_m: 0.22
      canopy_radius_m: 2
      rgb: [0.55, 0.27, 0.17]
      trunk_rgb: [0.33, 0.27, 0.2]
    - kind: sphere
      base_W_m: [90, 6, 0]
      height_m: 4
      radius_m: 0.8
      canopy_radius_m: 2
      rgb: [0.25, 0.35, 0.85]
      trunk_rgb: [0.33, 0.27, 0.2]
policy:
  type: paper_nn
  start_s: 1
  forward_speed_mps: 15
  ramp_s: 3
  max_speed_mps: 30
  max_yaw_rate_degps: 200
  distance:
    source: fixed
    fixed_m: 10
    target_radius_m: 0.15
  lost:
    hold_s: 0.5
    search_yaw_rate_degps: 0
    search_forward_speed_mps: 0
  params:
    policy_file: policy/networks/paper_ibvs.json
    yaw_gain_radps_per_px: 0.002
    v_z_min_mps: 0.1
    v_z_max_mps: 15
    c_z_min_m: 0.5
    c_z_max_m: 50
termination:
  target_lost_s: 2
campaign:
  runs: 1
  seed: 7
  vary:
    initial.attitude_rpy_deg[2]:
      grid:
        - -30
        - 0
        - 30
    target.position_ned_m[2]:
      grid:
        - -16
        - -13
        - -10
    target.position_ned_m[0]:
      grid:
        - 25
        - 40
        - 55
