# Hand-cut seed: plug-in and TorchScript policy params (only read, never loaded here).
name: fuzz_seed_plugin
vehicle: vehicles/paper_quad.yaml
target: {present: true}
policy:
  type: plugin
  params: {}
campaign: {runs: 1}
