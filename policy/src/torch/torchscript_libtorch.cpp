// TorchScript policy plug-ins: load a LibTorch module, feed it the observation vector, read
// back [v_x, v_y, v_z, omega_y] (part of the isim_torch module).
#include <ATen/Parallel.h>
#include <c10/core/InferenceMode.h>
#include <torch/script.h>

#include <cmath>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "isim/base/errors.hpp"
#include "libtorch_parts.hpp"

namespace isim::policy {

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

std::unique_ptr<Policy> LibTorchScriptPolicy(const TorchScriptParams& params, const std::string& base_dir) {
  return std::make_unique<TorchScriptPolicy>(params, base_dir);
}

}  // namespace isim::policy
