// The integrator factory: the scheme a scenario's `integrator.type` names.
#include "integrators.hpp"
#include "isim/base/errors.hpp"

namespace isim::sim {

std::unique_ptr<Integrator> MakeIntegrator(const IntegratorConfig& c, const VehicleParams& p,
                                           double input_interval_s) {
  if (c.type == "cvode") return MakeCvodeIntegrator(c, p);
  if (c.type == "rk4") return MakeRk4Integrator(c, p, input_interval_s);
  throw InputError("integrator.type: unknown integrator '" + c.type + "' (rk4, cvode)");
}

}  // namespace isim::sim
