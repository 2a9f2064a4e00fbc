name: effects_exposure_too_long
vehicle: vehicles/paper_quad.yaml
duration_s: 5
camera:
  rate_hz: 30
sensor:
  source: render
  effects:
    motion_blur: {exposure_s: 0.05}
