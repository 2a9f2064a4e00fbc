// TorchScript policy plug-ins: a Policy backed by a LibTorch module saved from Python
// (torch.jit.script(...).save("policy.pt")) or from C++, so a policy fine-tuned in Python runs
// unchanged. See policy/README-plugins.md.
//
// The module's forward(x) takes the observation vector below (a 1-D tensor of
// kObservationVectorSize values, float64 by default) and returns 4 values
// [v_x, v_y, v_z, omega_y]: the gimbal-frame velocity command (m/s; x right, y down,
// z forward) and the yaw rate about the gimbal y (down) axis (rad/s). A tensor of shape [4] or
// [1, 4] is accepted, of any floating dtype.
//
// This header does not include LibTorch; only the isim_policy_torch target links it.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "isim/policy/policy.hpp"

namespace isim::policy {

// Layout of the observation vector (indices into ObservationVector's result). Units and
// frames as in Observation (policy.hpp). Non-finite entries are replaced so a network never
// sees NaN or inf: target_age_s is -1 if no detection was ever received (age = +inf), c_z_m is
// -1 when no distance estimate is configured (NaN).
enum ObservationIndex : int {
  kObsT = 0,             // t_s, s
  kObsValid = 1,         // target_valid: 1 or 0
  kObsAge = 2,           // target_age_s, s (-1: never seen)
  kObsPBarX = 3,         // p̄_x, normalised, right (-)
  kObsPBarY = 4,         // p̄_y, normalised, down (-)
  kObsPxX = 5,           // p_x, px from the image centre, right
  kObsPxY = 6,           // p_y, px from the image centre, down
  kObsBoxW = 7,          // bounding-box width, px
  kObsBoxH = 8,          // bounding-box height, px
  kObsFocal = 9,         // f_oc, px
  kObsQw = 10,           // q_WB (body -> NED) w
  kObsQx = 11,           // q_WB x
  kObsQy = 12,           // q_WB y
  kObsQz = 13,           // q_WB z
  kObsYaw = 14,          // yaw_rad, rad
  kObsVWx = 15,          // v_W north, m/s
  kObsVWy = 16,          // v_W east, m/s
  kObsVWz = 17,          // v_W down, m/s
  kObsVGx = 18,          // v_G right, m/s
  kObsVGy = 19,          // v_G down, m/s
  kObsVGz = 20,          // v_G forward, m/s
  kObsWBx = 21,          // w_B roll rate (FRD x), rad/s
  kObsWBy = 22,          // w_B pitch rate (FRD y), rad/s
  kObsWBz = 23,          // w_B yaw rate (FRD z), rad/s
  kObsForwardSpeed = 24, // forward_speed_cmd_mps, m/s
  kObsCz = 25,           // c_z_m, m (-1: no estimate)
  kObsCzSource = 26,     // c_z_source: 0 none, 1 true, 2 fixed, 3 box size
  kObservationVectorSize = 27
};

// The observation as the vector above (kObservationVectorSize doubles).
std::vector<double> ObservationVector(const Observation& obs);

// Scenario parameters of `policy: {type: torchscript, params: {...}}`.
struct TorchScriptParams {
  std::string path;               // the .pt file; relative: against the scenario's folder
  std::string dtype = "float64";  // dtype of the input tensor: float64 or float32

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("path", &path);
    a->VisitChoice("dtype", &dtype, {"float64", "float32"});
  }
};

// Loads the module (CPU, eval mode) and sets LibTorch to one intra-op thread for the process
// (runs of a campaign parallelise across processes/threads, not inside one inference). Act runs
// forward under inference mode. If the module defines a method reset(self, seed: int),
// Reset(seed) calls it; otherwise Reset does nothing. name() is "torchscript:<file name>".
// `base_dir` resolves a relative params.path (empty: the working directory).
// Throws isim::InputError naming the file if the path is empty or the file is missing, if
// torch::jit::load fails (with LibTorch's message), if the module has no forward method, or if
// dtype is not float64/float32.
// Act throws std::runtime_error naming the file if forward fails (with LibTorch's message) or
// returns anything but 4 values (naming what it returned), or returns non-finite values.
// The module MakeTorchScriptPolicy loads: params.path, relative to `base_dir`, made absolute.
std::string TorchScriptModulePath(const TorchScriptParams& params, const std::string& base_dir);
std::unique_ptr<Policy> MakeTorchScriptPolicy(const TorchScriptParams& params,
                                              const std::string& base_dir);

}  // namespace isim::policy
