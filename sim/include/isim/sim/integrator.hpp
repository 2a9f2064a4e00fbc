// Integrators over the plant dynamics (conventions #2): SUNDIALS CVODE for production runs, a
// fixed-step RK4 over the same f for cross-checks. Both hold the rotor commands constant over
// one Advance call (zero-order hold) and stop at the first ground contact inside it.
#pragma once

#include <array>
#include <memory>
#include <string>

#include "isim/sim/plant.hpp"
#include "isim/base/serialize.hpp"

namespace isim::sim {

struct IntegratorConfig {
  std::string type = "cvode";        // "cvode" or "rk4"
  // "adams" (Adams-Moulton, fixed-point iteration: the plant is not stiff at these rates) or
  // "bdf" (Newton with a dense finite-difference Jacobian).
  std::string cvode_method = "adams";
  double rtol = 1e-7;                // CVODE relative tolerance
  double atol = 1e-9;                // CVODE absolute tolerance (all components)
  double max_step_s = 0.0;           // CVODE maximum internal step (0: unlimited)
  int max_num_steps = 20000;         // CVODE steps allowed per Advance call
  // CVODE restarts (CVodeReInit) at every control tick, where the held input jumps. false keeps
  // its history across ticks and relies on tstop and error control instead.
  bool reinit_at_ticks = true;
  double rk4_step_s = 0.001;         // RK4 step (shortened to divide each interval exactly)

  template <class Archive>
  void Serialize(Archive* a) {
    a->VisitChoice("type", &type, {"cvode", "rk4"});
    a->VisitChoice("cvode_method", &cvode_method, {"bdf", "adams"});
    a->Visit("rtol", &rtol, Bounds::Open(0.0, 1.0));
    a->Visit("atol", &atol, Bounds::Positive());
    a->Visit("max_step_s", &max_step_s, Bounds::NonNegative());
    a->Visit("max_num_steps", &max_num_steps, Bounds::Closed(1, 1e9));
    a->Visit("reinit_at_ticks", &reinit_at_ticks);
    a->Visit("rk4_step_s", &rk4_step_s, Bounds::Open(0.0, 1.0));
  }
};

enum class AdvanceStatus {
  kOk,             // reached t_to
  kGroundContact,  // stopped at the time the vehicle reached the ground (p_d = ground_d)
  kFailure,        // integrator error; see Integrator::last_error()
};

class Integrator {
 public:
  virtual ~Integrator() = default;
  // Sets the state at time t (also after any external change of the state).
  virtual void Reset(double t_s, const double* x) = 0;
  // Integrates from the current time to t_to_s with `input` held. On kGroundContact the state
  // and time are those at contact. ground_d_m: the ground's NED down coordinate; a state below
  // it (p_d > ground_d) while descending stops the step. Pass +inf for no ground.
  virtual AdvanceStatus Advance(double t_to_s, const PlantInput& input, double ground_d_m) = 0;
  virtual double time() const = 0;
  virtual const double* state() const = 0;  // kStateSize doubles
  virtual const std::string& last_error() const = 0;
  // Counters for benchmarks: right-hand-side evaluations, internal steps.
  virtual long long rhs_evaluations() const = 0;
  virtual long long steps() const = 0;
};

// Throws InputError for an unknown type.
std::unique_ptr<Integrator> MakeIntegrator(const IntegratorConfig& config,
                                           const VehicleParams& params);

}  // namespace isim::sim
