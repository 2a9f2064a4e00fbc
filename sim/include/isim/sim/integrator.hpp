// Integrators over the plant dynamics (conventions #2). The rotor commands are held over one
// Advance call (zero-order hold); the rotor states follow them in closed form (RotorResponse),
// so the rigid-body right-hand side is smooth inside an interval and the thrust is continuous
// across intervals. Both integrators stop at the first ground contact inside an interval and
// give the state at requested times inside it (dense output), without changing their steps.
//
//   rk4   (default) classical Runge-Kutta 4 aligned with the input grid: rk4_substeps equal
//         steps per input interval (the runner's rate tick). Fixed-size, no heap, the
//         right-hand side inlined. Dense output: the method's continuous extension of order 3
//         (Hairer, Norsett & Wanner I, II.6: b1 = θ - 3θ²/2 + 2θ³/3, b2 = b3 = θ² - 2θ³/3,
//         b4 = -θ²/2 + 2θ³/3), local error O(h⁴): inside a step as accurate as at its end (test
//         Manoeuvre.DenseOutputMatchesTheReferenceAndChangesNothing).
//   cvode SUNDIALS CVODE (Adams-Moulton with fixed-point iteration, or BDF with Newton), the
//         adaptive reference: per-component tolerances, stop time at every input change and no
//         restart there (the right-hand side is continuous); re-initialised only by Reset (a
//         ground contact, a lift-off, an external change of the state). Ground contact by its
//         root finder. One internal step at a time (CV_ONE_STEP); dense output is CVODE's
//         interpolant after each step (CVodeGetDky), which leaves its steps as they are. `reference: true` selects BDF at rtol 1e-11 with tiny atol (the tests'
//         reference solution).
#pragma once

#include <array>
#include <memory>
#include <string>

#include "isim/base/serialize.hpp"
#include "isim/sim/plant.hpp"

namespace isim::sim {

// CVODE absolute tolerances per state component.
struct AbsoluteTolerances {
  double position_m = 1e-5;
  double velocity_mps = 1e-5;
  double quaternion = 1e-7;
  double rate_radps = 1e-6;

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("position_m", &position_m, Bounds::Positive());
    a->Visit("velocity_mps", &velocity_mps, Bounds::Positive());
    a->Visit("quaternion", &quaternion, Bounds::Positive());
    a->Visit("rate_radps", &rate_radps, Bounds::Positive());
  }
};

struct IntegratorConfig {
  std::string type = "rk4";          // "rk4" (default) or "cvode"
  int rk4_substeps = 1;              // RK4 steps per input interval (rate tick)
  // "adams" (Adams-Moulton, fixed-point iteration: the plant is not stiff at these rates) or
  // "bdf" (Newton with a dense finite-difference Jacobian).
  std::string cvode_method = "adams";
  double rtol = 1e-7;                // CVODE relative tolerance
  AbsoluteTolerances atol;           // CVODE absolute tolerances
  double max_step_s = 0.0;           // CVODE maximum internal step (0: unlimited)
  int max_num_steps = 20000;         // CVODE steps allowed per Advance call
  bool reference = false;            // CVODE tight reference: BDF, rtol 1e-11, atol 1e-4 of the above

  template <class Archive>
  void Serialize(Archive* a) {
    a->VisitChoice("type", &type, {"rk4", "cvode"});
    a->Visit("rk4_substeps", &rk4_substeps, Bounds::Closed(1, 64));
    a->VisitChoice("cvode_method", &cvode_method, {"adams", "bdf"});
    a->Visit("rtol", &rtol, Bounds::Open(0.0, 1.0));
    a->Visit("atol", &atol);
    a->Visit("max_step_s", &max_step_s, Bounds::NonNegative());
    a->Visit("max_num_steps", &max_num_steps, Bounds::Closed(1, 1e9));
    a->Visit("reference", &reference);
  }

  // The tight CVODE configuration the tests compare against.
  static IntegratorConfig Reference() {
    IntegratorConfig c;
    c.type = "cvode";
    c.reference = true;
    return c;
  }
};

enum class AdvanceStatus {
  kOk,             // reached t_to
  kGroundContact,  // stopped at the time the vehicle reached the ground (p_d = ground_d)
  kFailure,        // integrator error; see Integrator::last_error()
};

// States wanted inside an interval: ascending times in (time(), t_to]; `x` receives kStateSize
// doubles per time reached (*filled of them: all, unless the interval stopped early).
struct DenseRequest {
  const double* t_s = nullptr;
  int count = 0;
  double* x = nullptr;
  int* filled = nullptr;
};

class Integrator {
 public:
  virtual ~Integrator() = default;
  // Sets the state at time t (also after any external change of the state).
  virtual void Reset(double t_s, const double* x) = 0;
  // Integrates from the current time to t_to_s with input.u held (the rotor states follow it
  // exactly) and input.wind held. On kGroundContact the state and time are those at contact.
  // ground_d_m: the ground's NED down coordinate; a state below it (p_d > ground_d) while
  // descending stops the interval. Pass +inf for no ground. `dense`: states inside the
  // interval, computed without changing the integration.
  virtual AdvanceStatus Advance(double t_to_s, const PlantInput& input, double ground_d_m,
                                const DenseRequest& dense = {}) = 0;
  virtual double time() const = 0;
  virtual const double* state() const = 0;  // kStateSize doubles
  virtual const std::string& last_error() const = 0;
  // Counters for benchmarks: right-hand-side evaluations, internal steps.
  virtual long long rhs_evaluations() const = 0;
  virtual long long steps() const = 0;
};

// input_interval_s: the period at which the caller changes the input (the rate tick); RK4
// steps are input_interval_s / rk4_substeps (longer Advance spans are split into such steps).
// Throws InputError for an unknown type.
std::unique_ptr<Integrator> MakeIntegrator(const IntegratorConfig& config, const VehicleParams& params,
                                           double input_interval_s = 1.0 / 800.0);

}  // namespace isim::sim
