name: missing_vehicle
vehicle: vehicles/no_such_quad.yaml
duration_s: 5
