name: controller_override
vehicle: vehicles/paper_quad.yaml
controller:
  MPC_XY_VEL_P_ACC: 2.5
duration_s: 1
