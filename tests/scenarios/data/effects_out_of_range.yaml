name: effects_out_of_range
vehicle: vehicles/paper_quad.yaml
duration_s: 5
sensor:
  source: render
  effects:
    rolling_shutter: {readout_s: 0.01, bands: 1}
