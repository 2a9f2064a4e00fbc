// TorchScript policy plug-ins: the observation vector they are fed and where their file is. The
// policy itself (load the module, run forward) is LibTorch code in the isim_torch module
// (torch/torchscript_libtorch.cpp), loaded when the first TorchScript policy is made.
#include "isim/policy/torchscript_policy.hpp"

#include <cmath>

#include "isim/base/paths.hpp"
#include "isim/policy/torch_module.hpp"

namespace isim::policy {

std::vector<double> ObservationVector(const Observation& o) {
  std::vector<double> x(kObservationVectorSize);
  x[kObsT] = o.t_s;
  x[kObsValid] = o.target_valid ? 1.0 : 0.0;
  x[kObsAge] = std::isfinite(o.target_age_s) ? o.target_age_s : -1.0;
  x[kObsPBarX] = o.p_bar.x();
  x[kObsPBarY] = o.p_bar.y();
  x[kObsPxX] = o.p_px.x();
  x[kObsPxY] = o.p_px.y();
  x[kObsBoxW] = o.box_size_px.x();
  x[kObsBoxH] = o.box_size_px.y();
  x[kObsFocal] = o.focal_px;
  x[kObsQw] = o.q_WB.w();
  x[kObsQx] = o.q_WB.x();
  x[kObsQy] = o.q_WB.y();
  x[kObsQz] = o.q_WB.z();
  x[kObsYaw] = o.yaw_rad;
  for (int i = 0; i < 3; ++i) {
    x[kObsVWx + i] = o.v_W_mps[i];
    x[kObsVGx + i] = o.v_G_mps[i];
    x[kObsWBx + i] = o.w_B_radps[i];
  }
  x[kObsForwardSpeed] = o.forward_speed_cmd_mps;
  x[kObsCz] = std::isfinite(o.c_z_m) ? o.c_z_m : -1.0;
  x[kObsCzSource] = static_cast<double>(static_cast<int>(o.c_z_source));
  return x;
}


std::string TorchScriptModulePath(const TorchScriptParams& params, const std::string& base_dir) {
  return ResolveAgainst(params.path, base_dir);
}

std::unique_ptr<Policy> MakeTorchScriptPolicy(const TorchScriptParams& params,
                                              const std::string& base_dir) {
  return Torch().MakeTorchScriptPolicy(params, base_dir);
}

}  // namespace isim::policy
