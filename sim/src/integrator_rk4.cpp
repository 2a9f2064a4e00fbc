// Classical Runge-Kutta 4 aligned with the input grid, the default integrator: rk4_substeps
// steps per input interval, the rotor states in closed form at the stages, the rigid-body
// right-hand side inlined, fixed-size arrays only.
#include <cmath>
#include <cstring>

#include "integrators.hpp"
#include "rigid_body.hpp"

namespace isim::sim {

namespace {

constexpr int kN = kRigidSize;

class Rk4Integrator final : public Integrator {
 public:
  Rk4Integrator(const IntegratorConfig& c, const VehicleParams& p, double input_interval_s)
      : model_(p), step_(input_interval_s / c.rk4_substeps) {
    Decays(step_, &decay_half_, &decay_full_);
  }

  void Reset(double t, const double* x) override {
    t_ = t;
    std::memcpy(x_, x, sizeof(x_));
  }

  AdvanceStatus Advance(double t_to, const PlantInput& in, double ground_d, const DenseRequest& dense) override {
    int next_out = 0;
    if (dense.filled) *dense.filled = 0;
    const double span = t_to - t_;
    if (span <= 0) return AdvanceStatus::kOk;
    const int n = std::max(1, static_cast<int>(std::ceil(span / step_ - 1e-9)));
    const double h = span / n;
    double dh = decay_half_, d1 = decay_full_;
    if (std::abs(h - step_) > 1e-12 * step_) Decays(h, &dh, &d1);  // a shortened interval
    const double t_start = t_;
    for (int k = 0; k < n; ++k) {
      const double t0 = t_, t1 = (k + 1 == n) ? t_to : t_start + (k + 1) * h;
      double k1[kN], k2[kN], k3[kN], k4[kN], y1[kN], r_half[4], r_end[4];
      Step(h, in, dh, d1, k1, k2, k3, k4, y1, r_half, r_end);
      rhs_ += 4;
      ++steps_;
      // Ground crossing inside this step: the contact time from the dense output's p_d.
      const double g0 = x_[kPos + 2] - ground_d, g1 = y1[kPos + 2] - ground_d;
      if (g0 < 0 && g1 >= 0) {
        const double theta = ContactTheta(h, ground_d, k1, k2, k3, k4);
        const double tc = t0 + theta * (t1 - t0);
        Fill(dense, &next_out, t0, tc, h, in, k1, k2, k3, k4, y1, r_end, /*tc_is_end=*/false);
        double xc[kStateSize];
        Interpolate(theta, h, in, k1, k2, k3, k4, xc);
        xc[kPos + 2] = ground_d;
        std::memcpy(x_, xc, sizeof(x_));
        t_ = tc;
        return AdvanceStatus::kGroundContact;
      }
      Fill(dense, &next_out, t0, t1, h, in, k1, k2, k3, k4, y1, r_end, /*tc_is_end=*/true);
      std::memcpy(x_, y1, sizeof(y1));
      for (int i = 0; i < 4; ++i) x_[kRotor + i] = r_end[i];
      Normalise(x_);
      t_ = t1;
      for (int i = 0; i < kN; ++i)
        if (!std::isfinite(x_[i])) {
          error_ = "non-finite state";
          return AdvanceStatus::kFailure;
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
  void Decays(double h, double* half, double* full) const {
    *half = std::exp(-0.5 * h / model_.rotor_time_constant_s);
    *full = std::exp(-h / model_.rotor_time_constant_s);
  }

  // One step from x_ (rigid body and rotor states at its start) with the rotor command held.
  void Step(double h, const PlantInput& in, double dh, double d1, double* k1, double* k2, double* k3,
            double* k4, double* y1, double* r_half, double* r_end) const {
    const double* r0 = x_ + kRotor;
    for (int i = 0; i < 4; ++i) {
      r_half[i] = RotorResponse(r0[i], in.u[i], dh);
      r_end[i] = RotorResponse(r0[i], in.u[i], d1);
    }
    double tmp[kN];
    detail::RigidBody(model_, x_, r0, in, k1);
    for (int i = 0; i < kN; ++i) tmp[i] = x_[i] + 0.5 * h * k1[i];
    detail::RigidBody(model_, tmp, r_half, in, k2);
    for (int i = 0; i < kN; ++i) tmp[i] = x_[i] + 0.5 * h * k2[i];
    detail::RigidBody(model_, tmp, r_half, in, k3);
    for (int i = 0; i < kN; ++i) tmp[i] = x_[i] + h * k3[i];
    detail::RigidBody(model_, tmp, r_end, in, k4);
    for (int i = 0; i < kN; ++i) y1[i] = x_[i] + h / 6.0 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
  }

  // The continuous extension at θ in [0, 1] of the step from x_ (rotor states exact).
  void Interpolate(double theta, double h, const PlantInput& in, const double* k1, const double* k2,
                   const double* k3, const double* k4, double* x) const {
    const double t2 = theta * theta, t3 = t2 * theta;
    const double b1 = theta - 1.5 * t2 + (2.0 / 3.0) * t3;
    const double b23 = t2 - (2.0 / 3.0) * t3;
    const double b4 = -0.5 * t2 + (2.0 / 3.0) * t3;
    for (int i = 0; i < kN; ++i) x[i] = x_[i] + h * (b1 * k1[i] + b23 * (k2[i] + k3[i]) + b4 * k4[i]);
    const double d = std::exp(-theta * h / model_.rotor_time_constant_s);
    for (int i = 0; i < 4; ++i) x[kRotor + i] = RotorResponse(x_[kRotor + i], in.u[i], d);
    Normalise(x);
  }

  // Writes the requested states with t in (t0, t_until]; the step's end state exactly.
  void Fill(const DenseRequest& dense, int* next, double t0, double t_until, double h, const PlantInput& in,
            const double* k1, const double* k2, const double* k3, const double* k4, const double* y1,
            const double* r_end, bool until_is_end) const {
    for (; *next < dense.count && dense.t_s[*next] <= t_until; ++*next) {
      double* out = dense.x + static_cast<std::ptrdiff_t>(*next) * kStateSize;
      const double t = dense.t_s[*next];
      if (until_is_end && t == t_until) {
        std::memcpy(out, y1, sizeof(double) * kN);
        for (int i = 0; i < 4; ++i) out[kRotor + i] = r_end[i];
        Normalise(out);
      } else {
        Interpolate((t - t0) / h, h, in, k1, k2, k3, k4, out);
      }
      ++*dense.filled;
    }
  }

  // θ in (0, 1] where the dense output's p_d reaches the ground (bisection; p_d rises there).
  double ContactTheta(double h, double ground_d, const double* k1, const double* k2, const double* k3,
                      const double* k4) const {
    auto pd = [&](double th) {
      const double t2 = th * th, t3 = t2 * th;
      const double b1 = th - 1.5 * t2 + (2.0 / 3.0) * t3, b23 = t2 - (2.0 / 3.0) * t3, b4 = -0.5 * t2 + (2.0 / 3.0) * t3;
      const int i = kPos + 2;
      return x_[i] + h * (b1 * k1[i] + b23 * (k2[i] + k3[i]) + b4 * k4[i]) - ground_d;
    };
    double lo = 0.0, hi = 1.0;
    for (int it = 0; it < 60 && hi - lo > 1e-15; ++it) {
      const double mid = 0.5 * (lo + hi);
      (pd(mid) < 0 ? lo : hi) = mid;
    }
    return hi;
  }

  static void Normalise(double* x) {
    const double n = std::sqrt(x[kQuat] * x[kQuat] + x[kQuat + 1] * x[kQuat + 1] + x[kQuat + 2] * x[kQuat + 2] +
                               x[kQuat + 3] * x[kQuat + 3]);
    if (n > 0)
      for (int i = 0; i < 4; ++i) x[kQuat + i] /= n;
  }

  const PlantModel model_;
  const double step_;               // nominal step (s)
  double decay_half_, decay_full_;  // rotor decay over half and a whole nominal step
  double t_ = 0;
  double x_[kStateSize] = {};
  std::string error_;
  long long rhs_ = 0, steps_ = 0;
};

}  // namespace

std::unique_ptr<Integrator> MakeRk4Integrator(const IntegratorConfig& c, const VehicleParams& p,
                                              double input_interval_s) {
  return std::make_unique<Rk4Integrator>(c, p, input_interval_s);
}

}  // namespace isim::sim
