// PX4 multicopter control parameters, by their PX4 names and in PX4's own units
// (degrees and degrees/s where PX4 uses them). Defaults are PX4 main's; the vehicle file
// overrides what differs (MPC_THR_HOVER, MPC_XY_VEL_MAX, ...).
#pragma once

#include "isim/base/serialize.hpp"

namespace isim::control {

struct Px4Params {
  // Velocity PID (acceleration per m/s error; per m/s*s for I; per m/s^2 for D).
  double MPC_XY_VEL_P_ACC = 1.8;
  double MPC_XY_VEL_I_ACC = 0.4;
  double MPC_XY_VEL_D_ACC = 0.2;
  double MPC_Z_VEL_P_ACC = 4.0;
  double MPC_Z_VEL_I_ACC = 2.0;
  double MPC_Z_VEL_D_ACC = 0.0;
  // Thrust (normalised, 0..1).
  double MPC_THR_HOVER = 0.5;
  double MPC_THR_MIN = 0.12;
  double MPC_THR_MAX = 1.0;
  double MPC_THR_XY_MARG = 0.3;
  int MPC_ACC_DECOUPLE = 1;  // 1: horizontal acceleration decoupled from vertical
  // Limits.
  double MPC_TILTMAX_AIR = 45.0;  // deg
  double MPC_XY_VEL_MAX = 12.0;   // m/s
  double MPC_Z_VEL_MAX_UP = 3.0;  // m/s
  double MPC_Z_VEL_MAX_DN = 1.5;  // m/s
  double MPC_VELD_LP = 5.0;       // Hz, low-pass on the velocity derivative (D term)
  // Attitude P.
  double MC_ROLL_P = 4.0;        // 1/s
  double MC_PITCH_P = 4.0;       // 1/s
  double MC_YAW_P = 2.8;         // 1/s
  double MC_YAW_WEIGHT = 0.4;    // 0..1
  double MC_ROLLRATE_MAX = 220;  // deg/s
  double MC_PITCHRATE_MAX = 220; // deg/s
  double MC_YAWRATE_MAX = 200;   // deg/s
  // Rate PID (normalised torque per rad/s error), per axis.
  double MC_ROLLRATE_P = 0.15, MC_ROLLRATE_I = 0.2, MC_ROLLRATE_D = 0.003, MC_ROLLRATE_FF = 0.0,
         MC_ROLLRATE_K = 1.0, MC_RR_INT_LIM = 0.30;
  double MC_PITCHRATE_P = 0.15, MC_PITCHRATE_I = 0.2, MC_PITCHRATE_D = 0.003,
         MC_PITCHRATE_FF = 0.0, MC_PITCHRATE_K = 1.0, MC_PR_INT_LIM = 0.30;
  double MC_YAWRATE_P = 0.2, MC_YAWRATE_I = 0.1, MC_YAWRATE_D = 0.0, MC_YAWRATE_FF = 0.0,
         MC_YAWRATE_K = 1.0, MC_YR_INT_LIM = 0.30;
  double MC_YAW_TQ_CUTOFF = 2.0;  // Hz, low-pass on the yaw torque
  // Sensor filtering in the rate loop.
  double IMU_GYRO_CUTOFF = 40.0;   // Hz, gyro low-pass
  double IMU_DGYRO_CUTOFF = 20.0;  // Hz, gyro-derivative low-pass (rate D term)

  template <class Archive>
  void Serialize(Archive* a) {
    const Bounds nn = Bounds::NonNegative();
    a->Visit("MPC_XY_VEL_P_ACC", &MPC_XY_VEL_P_ACC, Bounds::Positive());
    a->Visit("MPC_XY_VEL_I_ACC", &MPC_XY_VEL_I_ACC, nn);
    a->Visit("MPC_XY_VEL_D_ACC", &MPC_XY_VEL_D_ACC, nn);
    a->Visit("MPC_Z_VEL_P_ACC", &MPC_Z_VEL_P_ACC, Bounds::Positive());
    a->Visit("MPC_Z_VEL_I_ACC", &MPC_Z_VEL_I_ACC, nn);
    a->Visit("MPC_Z_VEL_D_ACC", &MPC_Z_VEL_D_ACC, nn);
    a->Visit("MPC_THR_HOVER", &MPC_THR_HOVER, Bounds::Closed(0.05, 0.9));
    a->Visit("MPC_THR_MIN", &MPC_THR_MIN, Bounds::Closed(0.0, 1.0));
    a->Visit("MPC_THR_MAX", &MPC_THR_MAX, Bounds{0.0, 1.0, true, false});
    a->Visit("MPC_THR_XY_MARG", &MPC_THR_XY_MARG, Bounds::Closed(0.0, 0.5));
    a->Visit("MPC_ACC_DECOUPLE", &MPC_ACC_DECOUPLE, Bounds::Closed(0, 1));
    a->Visit("MPC_TILTMAX_AIR", &MPC_TILTMAX_AIR, Bounds{0.0, 89.0, true, false});
    a->Visit("MPC_XY_VEL_MAX", &MPC_XY_VEL_MAX, Bounds::Positive());
    a->Visit("MPC_Z_VEL_MAX_UP", &MPC_Z_VEL_MAX_UP, Bounds::Positive());
    a->Visit("MPC_Z_VEL_MAX_DN", &MPC_Z_VEL_MAX_DN, Bounds::Positive());
    a->Visit("MPC_VELD_LP", &MPC_VELD_LP, Bounds::Positive());
    a->Visit("MC_ROLL_P", &MC_ROLL_P, nn);
    a->Visit("MC_PITCH_P", &MC_PITCH_P, nn);
    a->Visit("MC_YAW_P", &MC_YAW_P, nn);
    a->Visit("MC_YAW_WEIGHT", &MC_YAW_WEIGHT, Bounds::Closed(0.0, 1.0));
    a->Visit("MC_ROLLRATE_MAX", &MC_ROLLRATE_MAX, Bounds::Positive());
    a->Visit("MC_PITCHRATE_MAX", &MC_PITCHRATE_MAX, Bounds::Positive());
    a->Visit("MC_YAWRATE_MAX", &MC_YAWRATE_MAX, Bounds::Positive());
    a->Visit("MC_ROLLRATE_P", &MC_ROLLRATE_P, nn);
    a->Visit("MC_ROLLRATE_I", &MC_ROLLRATE_I, nn);
    a->Visit("MC_ROLLRATE_D", &MC_ROLLRATE_D, nn);
    a->Visit("MC_ROLLRATE_FF", &MC_ROLLRATE_FF, nn);
    a->Visit("MC_ROLLRATE_K", &MC_ROLLRATE_K, Bounds::Positive());
    a->Visit("MC_RR_INT_LIM", &MC_RR_INT_LIM, nn);
    a->Visit("MC_PITCHRATE_P", &MC_PITCHRATE_P, nn);
    a->Visit("MC_PITCHRATE_I", &MC_PITCHRATE_I, nn);
    a->Visit("MC_PITCHRATE_D", &MC_PITCHRATE_D, nn);
    a->Visit("MC_PITCHRATE_FF", &MC_PITCHRATE_FF, nn);
    a->Visit("MC_PITCHRATE_K", &MC_PITCHRATE_K, Bounds::Positive());
    a->Visit("MC_PR_INT_LIM", &MC_PR_INT_LIM, nn);
    a->Visit("MC_YAWRATE_P", &MC_YAWRATE_P, nn);
    a->Visit("MC_YAWRATE_I", &MC_YAWRATE_I, nn);
    a->Visit("MC_YAWRATE_D", &MC_YAWRATE_D, nn);
    a->Visit("MC_YAWRATE_FF", &MC_YAWRATE_FF, nn);
    a->Visit("MC_YAWRATE_K", &MC_YAWRATE_K, Bounds::Positive());
    a->Visit("MC_YR_INT_LIM", &MC_YR_INT_LIM, nn);
    a->Visit("MC_YAW_TQ_CUTOFF", &MC_YAW_TQ_CUTOFF, Bounds::Positive());
    a->Visit("IMU_GYRO_CUTOFF", &IMU_GYRO_CUTOFF, Bounds::Positive());
    a->Visit("IMU_DGYRO_CUTOFF", &IMU_DGYRO_CUTOFF, Bounds::Positive());
  }
};

}  // namespace isim::control
