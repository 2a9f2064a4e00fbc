// Fixed-step classical Runge-Kutta 4 over the plant dynamics, the cross-check integrator.
#include <cmath>
#include <cstring>

#include "integrators.hpp"

namespace isim::sim {

namespace {

class Rk4Integrator final : public Integrator {
 public:
  Rk4Integrator(const IntegratorConfig& c, const VehicleParams& p) : cfg_(c), params_(p) {}

  void Reset(double t, const double* x) override {
    t_ = t;
    std::memcpy(x_, x, sizeof(x_));
  }

  AdvanceStatus Advance(double t_to, const PlantInput& in, double ground_d) override {
    const double span = t_to - t_;
    if (span <= 0) return AdvanceStatus::kOk;
    const int n = std::max(1, static_cast<int>(std::ceil(span / cfg_.rk4_step_s - 1e-9)));
    const double h = span / n;
    const double t0 = t_;
    for (int k = 0; k < n; ++k) {
      double prev[kStateSize];
      std::memcpy(prev, x_, sizeof(x_));
      Step(h, in);
      ++steps_;
      t_ = (k + 1 == n) ? t_to : t0 + (k + 1) * h;
      NormaliseQuaternion();
      if (!std::isfinite(x_[kPos + 2])) {
        error_ = "non-finite state";
        return AdvanceStatus::kFailure;
      }
      // Ground crossing inside this step: locate it by linear interpolation of p_d.
      const double g0 = prev[kPos + 2] - ground_d, g1 = x_[kPos + 2] - ground_d;
      if (g0 < 0 && g1 >= 0) {
        const double s = g0 / (g0 - g1);
        for (int i = 0; i < kStateSize; ++i) x_[i] = prev[i] + s * (x_[i] - prev[i]);
        x_[kPos + 2] = ground_d;
        t_ = t_ - h + s * h;
        NormaliseQuaternion();
        return AdvanceStatus::kGroundContact;
      }
    }
    return AdvanceStatus::kOk;
  }

  double time() const override { return t_; }
  const double* state() const override { return x_; }
  const std::string& last_error() const override { return error_; }
  long long rhs_evaluations() const override { return rhs_; }
  long long steps() const override { return steps_; }

 private:
  void Step(double h, const PlantInput& in) {
    double k1[kStateSize], k2[kStateSize], k3[kStateSize], k4[kStateSize], tmp[kStateSize];
    Dynamics(params_, x_, in, k1);
    for (int i = 0; i < kStateSize; ++i) tmp[i] = x_[i] + 0.5 * h * k1[i];
    Dynamics(params_, tmp, in, k2);
    for (int i = 0; i < kStateSize; ++i) tmp[i] = x_[i] + 0.5 * h * k2[i];
    Dynamics(params_, tmp, in, k3);
    for (int i = 0; i < kStateSize; ++i) tmp[i] = x_[i] + h * k3[i];
    Dynamics(params_, tmp, in, k4);
    for (int i = 0; i < kStateSize; ++i) x_[i] += h / 6.0 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
    rhs_ += 4;
  }
  void NormaliseQuaternion() {
    const double n = std::sqrt(x_[kQuat] * x_[kQuat] + x_[kQuat + 1] * x_[kQuat + 1] +
                               x_[kQuat + 2] * x_[kQuat + 2] + x_[kQuat + 3] * x_[kQuat + 3]);
    if (n > 0)
      for (int i = 0; i < 4; ++i) x_[kQuat + i] /= n;
  }

  IntegratorConfig cfg_;
  VehicleParams params_;
  double t_ = 0;
  double x_[kStateSize] = {};
  std::string error_;
  long long rhs_ = 0, steps_ = 0;
};

}  // namespace

std::unique_ptr<Integrator> MakeRk4Integrator(const IntegratorConfig& c, const VehicleParams& p) {
  return std::make_unique<Rk4Integrator>(c, p);
}

}  // namespace isim::sim
