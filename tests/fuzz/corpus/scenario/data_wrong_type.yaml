name: wrong_type
vehicle: vehicles/paper_quad.yaml
duration_s: five
