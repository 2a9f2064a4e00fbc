// TorchScript policy plug-ins: load a LibTorch module, feed it the observation vector, read
// back [v_x, v_y, v_z, omega_y].
#include "isim/policy/torchscript_policy.hpp"

#include "isim/base/paths.hpp"

#include <ATen/Parallel.h>
#include <c10/core/InferenceMode.h>
#include <torch/script.h>

#include <cmath>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "isim/base/errors.hpp"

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

namespace {

std::string ShapeString(const at::Tensor& t) {
  std::ostringstream s;
  s << "[";
  for (int64_t i = 0; i < t.dim(); ++i) s << (i ? ", " : "") << t.size(i);
  s << "] " << t.scalar_type();
  return s.str();
}

class TorchScriptPolicy final : public Policy {
 public:
  TorchScriptPolicy(const TorchScriptParams& params, const std::string& base_dir) {
    namespace fs = std::filesystem;
    if (params.path.empty()) throw InputError("TorchScript policy: params.path is empty");
    const fs::path p = TorchScriptModulePath(params, base_dir);
    std::error_code ec;
    file_ = p.string();
    name_ = "torchscript:" + p.filename().string();
    if (!fs::is_regular_file(p, ec)) {
      throw InputError(Prefix() + "file not found (params.path '" + params.path + "'" +
                       (base_dir.empty() ? std::string() : " relative to '" + base_dir + "'") +
                       ")");
    }
    if (params.dtype == "float64") {
      dtype_ = torch::kFloat64;
    } else if (params.dtype == "float32") {
      dtype_ = torch::kFloat32;
    } else {
      throw InputError(Prefix() + "dtype '" + params.dtype + "' is not float64 or float32");
    }
    // One intra-op thread: a policy call is tiny, and parallel runs must not oversubscribe.
    at::set_num_threads(1);
    try {
      module_ = torch::jit::load(file_, torch::kCPU);
    } catch (const c10::Error& e) {
      throw InputError(Prefix() + "torch::jit::load failed: " + e.what_without_backtrace());
    } catch (const std::exception& e) {
      throw InputError(Prefix() + "torch::jit::load failed: " + e.what());
    }
    module_.eval();
    if (!module_.find_method("forward")) {
      throw InputError(Prefix() + "module has no forward method");
    }
    has_reset_ = module_.find_method("reset").has_value();
  }

  void Reset(std::uint64_t seed) override {
    if (!has_reset_) return;
    c10::InferenceMode guard;
    try {
      module_.get_method("reset")({static_cast<int64_t>(seed)});
    } catch (const c10::Error& e) {
      throw std::runtime_error(Prefix() + "reset failed: " + e.what_without_backtrace());
    } catch (const std::exception& e) {
      throw std::runtime_error(Prefix() + "reset failed: " + e.what());
    }
  }

  Action Act(const Observation& obs) override {
    const std::vector<double> x = ObservationVector(obs);
    c10::InferenceMode guard;
    // A fresh tensor per call: a module may keep a reference to its input.
    at::Tensor in = torch::empty({kObservationVectorSize}, torch::dtype(torch::kFloat64));
    std::copy(x.begin(), x.end(), in.data_ptr<double>());
    if (dtype_ != torch::kFloat64) in = in.to(dtype_);
    c10::IValue out;
    try {
      out = module_.forward({in});
    } catch (const c10::Error& e) {
      throw std::runtime_error(Prefix() + "forward failed: " + e.what_without_backtrace());
    } catch (const std::exception& e) {
      throw std::runtime_error(Prefix() + "forward failed: " + e.what());
    }
    if (!out.isTensor()) {
      throw std::runtime_error(Prefix() + "forward must return a tensor of 4 values "
                               "[v_x, v_y, v_z, omega_y]; it returned a " + out.tagKind());
    }
    const at::Tensor t = out.toTensor();
    const bool shape_ok = (t.dim() == 1 && t.size(0) == 4) ||
                          (t.dim() == 2 && t.size(0) == 1 && t.size(1) == 4);
    if (!shape_ok || !t.is_floating_point()) {
      throw std::runtime_error(Prefix() + "forward must return a floating tensor of shape [4] or "
                               "[1, 4] = [v_x, v_y, v_z, omega_y]; it returned " + ShapeString(t));
    }
    const at::Tensor d = t.reshape({4}).to(torch::kFloat64).contiguous();
    const double* v = d.data_ptr<double>();
    Action a;
    a.v_G_mps = Eigen::Vector3d(v[0], v[1], v[2]);
    a.yaw_rate_radps = v[3];
    if (!a.v_G_mps.allFinite() || !std::isfinite(a.yaw_rate_radps)) {
      throw std::runtime_error(Prefix() + "forward returned a non-finite action");
    }
    return a;
  }

  std::string name() const override { return name_; }

 private:
  std::string Prefix() const { return "TorchScript policy '" + file_ + "': "; }

  std::string file_;
  std::string name_;
  torch::jit::Module module_;
  torch::ScalarType dtype_ = torch::kFloat64;
  bool has_reset_ = false;
};

}  // namespace

std::string TorchScriptModulePath(const TorchScriptParams& params, const std::string& base_dir) {
  return ResolveAgainst(params.path, base_dir);
}

std::unique_ptr<Policy> MakeTorchScriptPolicy(const TorchScriptParams& params,
                                              const std::string& base_dir) {
  return std::make_unique<TorchScriptPolicy>(params, base_dir);
}

}  // namespace isim::policy
