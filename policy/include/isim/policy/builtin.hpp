// The built-in policies. Each is pure (plain structs in, plain structs out) and uses the
// observation's commanded forward speed as v_z and the paper's yaw law ω_y = k·p_x (p_x in
// pixels, gimbal frame). Lost-target handling, the forward-speed ramp and the distance estimate
// c_z are done by the runner layer and arrive in the Observation.
#pragma once

#include <memory>
#include <string>

#include "isim/policy/policy.hpp"
#include "isim/base/serialize.hpp"

namespace isim::policy {

// paper_nn: v_x = c_θx(p̄_x, v_z, c_z), v_y = c_θy(p̄_y, v_z, c_z) from the JSON policy file.
struct PaperNnParams {
  std::string policy_file = "policy/networks/paper_ibvs.json";  // relative: to the source tree
  double yaw_gain_radps_per_px = 0.002;  // k in ω_y = k·p_x
  // Network inputs are clamped to the trained region of interest (Tab. ROIrange).
  double v_z_min_mps = 0.1, v_z_max_mps = 15.0;
  double c_z_min_m = 0.5, c_z_max_m = 50.0;

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("policy_file", &policy_file);
    a->Visit("yaw_gain_radps_per_px", &yaw_gain_radps_per_px, Bounds::Any());
    a->Visit("v_z_min_mps", &v_z_min_mps, Bounds::NonNegative());
    a->Visit("v_z_max_mps", &v_z_max_mps, Bounds::Positive());
    a->Visit("c_z_min_m", &c_z_min_m, Bounds::Positive());
    a->Visit("c_z_max_m", &c_z_max_m, Bounds::Positive());
  }
};

// ibvs: v_lat = -λ L̂_xy⁺ (ė* - L_z v_z - L_ω ω_y) with ė* = -λ e, using the reduced
// interaction matrix L_s' of the paper and the estimated c_z. Adaptive gain (ViSP
// vpAdaptiveGain): λ(x) = (λ0 - λ∞) exp(-λ'0 x / (λ0 - λ∞)) + λ∞ with x = ‖e‖.
struct IbvsParams {
  double lambda = 1.0;           // constant gain (1/s), when adaptive is false
  bool adaptive = true;
  double lambda_0 = 4.0;         // gain at ‖e‖ = 0
  double lambda_inf = 1.0;       // gain as ‖e‖ -> ∞
  double lambda_slope_0 = 30.0;  // dλ/d‖e‖ at 0 (magnitude)
  double max_lateral_mps = 12.0; // |(v_x, v_y)| clip
  double yaw_gain_radps_per_px = 0.002;

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("lambda", &lambda, Bounds::Positive());
    a->Visit("adaptive", &adaptive);
    a->Visit("lambda_0", &lambda_0, Bounds::Positive());
    a->Visit("lambda_inf", &lambda_inf, Bounds::Positive());
    a->Visit("lambda_slope_0", &lambda_slope_0, Bounds::Positive());
    a->Visit("max_lateral_mps", &max_lateral_mps, Bounds::Positive());
    a->Visit("yaw_gain_radps_per_px", &yaw_gain_radps_per_px, Bounds::Any());
  }
};

// pn: proportional navigation from the image. The line of sight λ̂ (NED) comes from the
// gimbal detection and the yaw; Ω = λ̂_prev × λ̂ / dt; a = N V_c Ω × λ̂ turns the commanded
// flight direction, and the command is that direction times the commanded forward speed.
struct PnParams {
  double navigation_constant = 4.0;  // N
  double max_accel_mps2 = 15.0;      // |a| clip
  double yaw_gain_radps_per_px = 0.002;

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("navigation_constant", &navigation_constant, Bounds::Closed(1.0, 10.0));
    a->Visit("max_accel_mps2", &max_accel_mps2, Bounds::Positive());
    a->Visit("yaw_gain_radps_per_px", &yaw_gain_radps_per_px, Bounds::Any());
  }
};

// pursuit: velocity along the line of sight at the commanded forward speed.
struct PursuitParams {
  double yaw_gain_radps_per_px = 0.002;

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("yaw_gain_radps_per_px", &yaw_gain_radps_per_px, Bounds::Any());
  }
};

// policy_file is resolved as PaperNnPolicyPath does.
std::unique_ptr<Policy> MakePaperNnPolicy(const PaperNnParams& p, const std::string& base_dir);
// The network file the paper_nn policy loads: policy_file as given if it exists, else beside the
// scenario (`base_dir`), else under the data folder (isim::DataDir(): the source tree, or the
// installed share/interceptsim; e.g. policy/networks/paper_ibvs.json).
std::string PaperNnPolicyPath(const PaperNnParams& p, const std::string& base_dir);
// The checks across the params' fields (the clamp ranges); throws FieldError keyed like params.
void ValidatePaperNnParams(const PaperNnParams& p);
std::unique_ptr<Policy> MakeIbvsPolicy(const IbvsParams& p);
std::unique_ptr<Policy> MakePnPolicy(const PnParams& p);
std::unique_ptr<Policy> MakePursuitPolicy(const PursuitParams& p);

// The paper's yaw law ω_y = k·p_x (p_x: the detection's gimbal x coordinate in pixels), rad/s.
double YawLaw(double k_radps_per_px, const Observation& o);

// ViSP-style adaptive gain λ(‖e‖).
double AdaptiveGain(const IbvsParams& p, double error_norm);
// Unit line of sight in the gimbal frame for normalised gimbal coordinates p̄.
Eigen::Vector3d LineOfSight_G(const Eigen::Vector2d& p_bar);

}  // namespace isim::policy
