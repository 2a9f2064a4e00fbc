name: repro
vehicle: vehicles/paper_quad.yaml
target: {present: true}
campaign:
  runs: 1
  vary:
    target.position_ned_m[0]: {grid: [0, 0]}
    target.position_ned_m[1]: {grid: [0, 0]}
    target.position_ned_m[2]: {grid: [0, 0]}
    initial.position_ned_m[0]: {grid: [0, 0]}
    initial.position_ned_m[1]: {grid: [0, 0]}
    initial.position_ned_m[2]: {grid: [0, 0]}
    initial.velocity_ned_mps[0]: {grid: [0, 0]}
    initial.velocity_ned_mps[1]: {grid: [0, 0]}
    initial.velocity_ned_mps[2]: {grid: [0, 0]}
    initial.attitude_rpy_deg[0]: {grid: [0, 0]}
    initial.attitude_rpy_deg[1]: {grid: [0, 0]}
    initial.attitude_rpy_deg[2]: {grid: [0, 0]}
    initial.body_rates_degps[0]: {grid: [0, 0]}
    initial.body_rates_degps[1]: {grid: [0, 0]}
    initial.body_rates_degps[2]: {grid: [0, 0]}
    wind.velocity_ned_mps[0]: {grid: [0, 0]}
    wind.velocity_ned_mps[1]: {grid: [0, 0]}
    wind.velocity_ned_mps[2]: {grid: [0, 0]}
    vehicle.inertia_kgm2[0]: {grid: [0, 0]}
    vehicle.inertia_kgm2[1]: {grid: [0, 0]}
    vehicle.inertia_kgm2[2]: {grid: [0, 0]}
    vehicle.drag_linear_Nspm[0]: {grid: [0, 0]}
    vehicle.drag_linear_Nspm[1]: {grid: [0, 0]}
    vehicle.drag_linear_Nspm[2]: {grid: [0, 0]}
    vehicle.drag_quadratic_Ns2pm2[0]: {grid: [0, 0]}
    vehicle.drag_quadratic_Ns2pm2[1]: {grid: [0, 0]}
    vehicle.drag_quadratic_Ns2pm2[2]: {grid: [0, 0]}
    vehicle.rot_damping_Nmspr[0]: {grid: [0, 0]}
    vehicle.rot_damping_Nmspr[1]: {grid: [0, 0]}
    vehicle.rot_damping_Nmspr[2]: {grid: [0, 0]}
    camera.mount_offset_B_m[0]: {grid: [0, 0]}
    camera.mount_offset_B_m[1]: {grid: [0, 0]}
