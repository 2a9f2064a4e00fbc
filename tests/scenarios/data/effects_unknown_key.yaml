name: effects_unknown_key
vehicle: vehicles/paper_quad.yaml
duration_s: 5
sensor:
  source: render
  effects:
    motion_blur: {exposre_s: 0.01}
