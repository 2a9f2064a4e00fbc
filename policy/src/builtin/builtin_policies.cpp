#include <algorithm>
#include <cmath>
#include <filesystem>

#include "isim/policy/builtin.hpp"
#include "isim/policy/method/policy_file.hpp"
#include "isim/base/data_dir.hpp"
#include "isim/base/errors.hpp"
#include "isim/render/image_kinematics.hpp"

namespace isim::policy {

double YawLaw(double k, const Observation& o) { return k * o.p_px.x(); }

namespace {

double RequireDistance(const Observation& o, const char* who) {
  if (!(o.c_z_m > 0) || !std::isfinite(o.c_z_m))
    throw std::runtime_error(std::string(who) + ": needs a positive distance estimate c_z (got " +
                             std::to_string(o.c_z_m) + "); set policy.distance");
  return o.c_z_m;
}

class PaperNnPolicy final : public Policy {
 public:
  PaperNnPolicy(const PaperNnParams& p, const method::PolicyFile& f) : p_(p), net_(f) {}
  void Reset(std::uint64_t) override {}
  std::string name() const override { return "paper_nn"; }
  Action Act(const Observation& o) override {
    const double vz = o.forward_speed_cmd_mps;
    const double vz_in = std::clamp(vz, p_.v_z_min_mps, p_.v_z_max_mps);
    const double cz_in = std::clamp(RequireDistance(o, "paper_nn"), p_.c_z_min_m, p_.c_z_max_m);
    const Eigen::Vector2d v = net_.Command(o.p_bar.x(), o.p_bar.y(), vz_in, cz_in);
    Action a;
    a.v_G_mps = Eigen::Vector3d(v.x(), v.y(), vz);
    a.yaw_rate_radps = YawLaw(p_.yaw_gain_radps_per_px, o);
    return a;
  }

 private:
  PaperNnParams p_;
  method::IbvsNetworkPolicy net_;
};

class IbvsPolicy final : public Policy {
 public:
  explicit IbvsPolicy(const IbvsParams& p) : p_(p) {}
  void Reset(std::uint64_t) override {}
  std::string name() const override { return "ibvs"; }
  Action Act(const Observation& o) override {
    const double cz = RequireDistance(o, "ibvs");
    const Eigen::Vector2d e = o.p_bar;
    const double vz = o.forward_speed_cmd_mps;
    const double w = YawLaw(p_.yaw_gain_radps_per_px, o);
    const double lambda = p_.adaptive ? AdaptiveGain(p_, e.norm()) : p_.lambda;
    // L_s' columns: v_x, v_y -> -I/c_z; v_z -> e/c_z; ω_y -> (-(1+px²), -px py).
    const Eigen::Vector2d L_w = render::ReducedImageJacobian(e, cz).col(3);
    // Solve -I/c_z v_lat = -λ e - (e/c_z) v_z - L_w ω for v_lat.
    Eigen::Vector2d v_lat = cz * lambda * e + e * vz + cz * L_w * w;
    const double n = v_lat.norm();
    if (n > p_.max_lateral_mps) v_lat *= p_.max_lateral_mps / n;
    Action a;
    a.v_G_mps = Eigen::Vector3d(v_lat.x(), v_lat.y(), vz);
    a.yaw_rate_radps = w;
    return a;
  }

 private:
  IbvsParams p_;
};

class PnPolicy final : public Policy {
 public:
  explicit PnPolicy(const PnParams& p) : p_(p) {}
  void Reset(std::uint64_t) override { have_prev_ = false; }
  std::string name() const override { return "pn"; }
  Action Act(const Observation& o) override {
    const Eigen::Vector3d los_W = GimbalToNed(o.yaw_rad, LineOfSight_G(o.p_bar));
    const double speed = o.forward_speed_cmd_mps;
    if (!have_prev_) {
      dir_W_ = los_W;  // start on the line of sight
    } else {
      const double dt = o.t_s - t_prev_;
      if (dt > 0) {
        const Eigen::Vector3d omega = los_prev_W_.cross(los_W) / dt;  // LOS rate, rad/s
        const double v_c = std::max(speed, o.v_W_mps.norm());
        Eigen::Vector3d acc = p_.navigation_constant * v_c * omega.cross(los_W);
        if (acc.norm() > p_.max_accel_mps2) acc *= p_.max_accel_mps2 / acc.norm();
        // Turn the flight direction by the commanded acceleration (normal to it).
        const double v_turn = std::max(speed, 1.0);
        dir_W_ = (dir_W_ + acc * dt / v_turn).normalized();
      }
    }
    have_prev_ = true;
    los_prev_W_ = los_W;
    t_prev_ = o.t_s;
    Action a;
    a.v_G_mps = NedToGimbal(o.yaw_rad, dir_W_ * speed);
    a.yaw_rate_radps = YawLaw(p_.yaw_gain_radps_per_px, o);
    return a;
  }

 private:
  PnParams p_;
  bool have_prev_ = false;
  Eigen::Vector3d los_prev_W_ = Eigen::Vector3d::UnitX(), dir_W_ = Eigen::Vector3d::UnitX();
  double t_prev_ = 0.0;
};

class PursuitPolicy final : public Policy {
 public:
  explicit PursuitPolicy(const PursuitParams& p) : p_(p) {}
  void Reset(std::uint64_t) override {}
  std::string name() const override { return "pursuit"; }
  Action Act(const Observation& o) override {
    Action a;
    a.v_G_mps = LineOfSight_G(o.p_bar) * o.forward_speed_cmd_mps;
    a.yaw_rate_radps = YawLaw(p_.yaw_gain_radps_per_px, o);
    return a;
  }

 private:
  PursuitParams p_;
};

}  // namespace

double AdaptiveGain(const IbvsParams& p, double x) {
  const double d = p.lambda_0 - p.lambda_inf;
  if (std::abs(d) < 1e-12) return p.lambda_0;
  return d * std::exp(-p.lambda_slope_0 * x / d) + p.lambda_inf;
}

Eigen::Vector3d LineOfSight_G(const Eigen::Vector2d& p_bar) {
  return Eigen::Vector3d(p_bar.x(), p_bar.y(), 1.0).normalized();
}

std::string PaperNnPolicyPath(const PaperNnParams& p, const std::string& base_dir) {
  namespace fs = std::filesystem;
  fs::path path(p.policy_file);
  std::error_code ec;  // e.g. a name too long for the file system: not there (fs::exists threw)
  if (path.is_relative() && !fs::exists(path, ec)) {
    const fs::path beside = fs::path(base_dir) / path;
    path = fs::exists(beside, ec) ? beside : fs::path(DataDir()) / path;
  }
  return path.string();
}

void ValidatePaperNnParams(const PaperNnParams& p) {
  if (!(p.v_z_min_mps < p.v_z_max_mps)) throw FieldError("v_z_max_mps", "must be greater than v_z_min_mps");
  if (!(p.c_z_min_m < p.c_z_max_m)) throw FieldError("c_z_max_m", "must be greater than c_z_min_m");
}

std::unique_ptr<Policy> MakePaperNnPolicy(const PaperNnParams& p, const std::string& base_dir) {
  ValidatePaperNnParams(p);
  return std::make_unique<PaperNnPolicy>(p, *method::LoadPolicyFileShared(PaperNnPolicyPath(p, base_dir)));
}

std::unique_ptr<Policy> MakeIbvsPolicy(const IbvsParams& p) { return std::make_unique<IbvsPolicy>(p); }
std::unique_ptr<Policy> MakePnPolicy(const PnParams& p) { return std::make_unique<PnPolicy>(p); }
std::unique_ptr<Policy> MakePursuitPolicy(const PursuitParams& p) {
  return std::make_unique<PursuitPolicy>(p);
}

}  // namespace isim::policy
