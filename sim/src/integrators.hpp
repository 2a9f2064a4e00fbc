// Private factory functions for the integrator implementations.
#pragma once

#include "isim/sim/integrator.hpp"

namespace isim::sim {
std::unique_ptr<Integrator> MakeRk4Integrator(const IntegratorConfig& c, const VehicleParams& p,
                                              double input_interval_s);
std::unique_ptr<Integrator> MakeCvodeIntegrator(const IntegratorConfig& c, const VehicleParams& p);
}  // namespace isim::sim
