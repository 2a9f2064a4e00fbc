# Hostile input: loop rates whose common tick would exceed 1 MHz with the camera's.
name: rates_lcm
vehicle: vehicles/paper_quad.yaml
rates: {velocity_hz: 97, attitude_hz: 89, rate_hz: 800, command_hz: 30, log_hz: 100}
camera: {rate_hz: 7}
target: {present: true, position_ned_m: [40, 5, -13]}
policy: {type: pursuit}
