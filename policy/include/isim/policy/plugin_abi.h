/* InterceptSim policy plug-in ABI, version 1: the C interface a shared-library policy exports.
 *
 * A plug-in is a shared library (.so) that defines the four functions declared at the bottom of
 * this file with C linkage. The simulator loads it with dlopen from the path given in the
 * scenario (`policy: {type: plugin, params: {path: ..., config: ...}}`), checks the ABI
 * version, creates one instance per run and calls act() once per policy tick (30 Hz default).
 * Pure C (C99) on purpose, so a plug-in can be written in C, C++, Rust, ... and built without
 * any InterceptSim header but this one. See policy/README-plugins.md and
 * policy/examples/example_plugin.c.
 *
 * Frames and units (the same as isim/policy/policy.hpp):
 *   W  NED world frame: x north, y east, z down.
 *   B  body frame FRD: x forward, y right, z down.
 *   G  virtual gimbal camera frame: origin at the vehicle, level (zero roll and pitch in NED),
 *      heading = vehicle yaw; x right, y down, z forward.
 *   Image coordinates are gimbal image coordinates with origin at the image centre, x right,
 *   y down; "normalised" coordinates are pixels / focal_px.
 *   Lengths in m, times in s, angles in rad, speeds in m/s, rates in rad/s, image sizes in px.
 *
 * Threading and state: the host calls the functions of one instance from one thread at a time.
 * Different instances (parallel runs of a campaign) may live in different threads at once, and
 * they share the library's global variables (dlopen loads a library once per process), so keep
 * all state in the instance.
 *
 * Errors: create returns NULL and act returns non-zero on failure, after writing a NUL-terminated
 * message of at most err_len bytes (including the NUL) into err. The host ends the run with
 * reason `policy_error` and that message; the rest of a campaign goes on. Do not let C++
 * exceptions escape (the host turns one into an error too, but that relies on the compiler).
 *
 * Versioning: any change to the structs or the functions' meaning bumps ISIM_POLICY_ABI_VERSION;
 * the host refuses a plug-in whose isim_policy_abi_version() differs from its own.
 */
#ifndef ISIM_POLICY_PLUGIN_ABI_H_
#define ISIM_POLICY_PLUGIN_ABI_H_

#include <stddef.h>
#include <stdint.h>

#define ISIM_POLICY_ABI_VERSION 1

/* Mark the four entry points as exported even when a plug-in builds with -fvisibility=hidden. */
#if defined(_WIN32)
#define ISIM_POLICY_EXPORT __declspec(dllexport)
#else
#define ISIM_POLICY_EXPORT __attribute__((visibility("default")))
#endif

#ifdef __cplusplus
extern "C" {
#endif

/* Where a distance estimate c_z comes from (isim_observation.c_z_source). */
#define ISIM_CZ_SOURCE_NONE 0     /* no estimate configured: c_z_m is NaN */
#define ISIM_CZ_SOURCE_TRUE 1     /* true distance from the simulator (an oracle) */
#define ISIM_CZ_SOURCE_FIXED 2    /* a fixed configured value (the paper's deployment: 10 m) */
#define ISIM_CZ_SOURCE_BOX_SIZE 3 /* estimated from the bounding-box size and the target radius */

/* What the policy sees at one tick: the latest detection and the vehicle's estimated state.
 * Field by field the same as isim::policy::Observation. Vectors are arrays [x, y, z]. */
typedef struct isim_observation {
  double t_s;                   /* time of this policy tick, s (0 at the start of the run) */

  /* Latest detection, converted into gimbal image coordinates. */
  int32_t target_valid;         /* 1: a detection is available; 0: target lost / never seen
                                   (then the image fields below hold the last values or 0) */
  double target_age_s;          /* now - capture time of the detection, s; +inf if none ever */
  double p_bar[2];              /* normalised gimbal image coordinates [x right, y down] (-) */
  double p_px[2];               /* gimbal image coordinates, px from the image centre */
  double box_size_px[2];        /* bounding-box [width, height], px */
  double focal_px;              /* camera focal length f_oc, px (p_px = p_bar * focal_px) */

  /* Vehicle state, as the flight controller estimates it. */
  double q_WB[4];               /* attitude body -> NED as a unit quaternion [w, x, y, z] */
  double yaw_rad;               /* heading (yaw of B in W, = heading of G), rad */
  double v_W_mps[3];            /* velocity in NED [north, east, down], m/s */
  double v_G_mps[3];            /* velocity in the gimbal frame [right, down, forward], m/s */
  double w_B_radps[3];          /* body rates in FRD [roll, pitch, yaw], rad/s */
  double forward_speed_cmd_mps; /* commanded speed along the gimbal z axis (the ramp), m/s */

  /* Optional distance to the target along the gimbal z axis. */
  double c_z_m;                 /* m; NaN when c_z_source == ISIM_CZ_SOURCE_NONE */
  int32_t c_z_source;           /* one of ISIM_CZ_SOURCE_* */
} isim_observation;

/* What the policy commands. Field by field the same as isim::policy::Action. The host rotates
 * v_G into a NED velocity setpoint with the current yaw and hands both to the PX4-like
 * controller. The host zero-fills the struct before each act() call. */
typedef struct isim_action {
  double v_G_mps[3];            /* velocity command, gimbal frame [right, down, forward], m/s */
  double yaw_rate_radps;        /* omega_y: rate about the gimbal y (down) axis, rad/s;
                                   positive turns right (clockwise seen from above) */
} isim_action;

/* Returns ISIM_POLICY_ABI_VERSION as the plug-in was compiled. Called once, after dlopen. */
ISIM_POLICY_EXPORT int isim_policy_abi_version(void);

/* Creates one policy instance for one run.
 *   config  the free-text `config` string from the scenario (never NULL; "" if none given);
 *           its syntax is the plug-in's own choice ("k=0.002 gain=3", JSON, a file path, ...).
 *   seed    drives anything random in the policy (the run's seed: same seed, same run).
 * Returns an opaque instance pointer, or NULL with a message in err (e.g. a bad config). */
ISIM_POLICY_EXPORT void* isim_policy_create(const char* config, uint64_t seed, char* err,
                                            size_t err_len);

/* One policy tick: reads *obs, writes *act. Returns 0 on success, non-zero with a message in
 * err on failure. obs and act are valid only during the call. */
ISIM_POLICY_EXPORT int isim_policy_act(void* self, const isim_observation* obs, isim_action* act,
                                       char* err, size_t err_len);

/* Frees an instance returned by isim_policy_create (never called with NULL). */
ISIM_POLICY_EXPORT void isim_policy_destroy(void* self);

/* Function pointer types the host resolves with dlsym. */
typedef int (*isim_policy_abi_version_fn)(void);
typedef void* (*isim_policy_create_fn)(const char*, uint64_t, char*, size_t);
typedef int (*isim_policy_act_fn)(void*, const isim_observation*, isim_action*, char*, size_t);
typedef void (*isim_policy_destroy_fn)(void*);

#ifdef __cplusplus
}  /* extern "C" */
#endif

#endif /* ISIM_POLICY_PLUGIN_ABI_H_ */
