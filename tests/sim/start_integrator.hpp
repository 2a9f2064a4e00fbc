// Test helper: an integrator started from a plant state (packed, Reset at t = 0) and the plant
// state an integrator holds (unpacked), the set-up and read-out every integration test repeats.
#pragma once

#include <memory>

#include "isim/sim/integrator.hpp"
#include "isim/sim/plant.hpp"

namespace isim::sim {

// `integrator` (e.g. from MakeIntegrator) reset at t = 0 to `start`.
inline std::unique_ptr<Integrator> StartFrom(std::unique_ptr<Integrator> integrator, const PlantState& start) {
  double x[kStateSize];
  start.Pack(x);
  integrator->Reset(0, x);
  return integrator;
}

// The integrator's current state.
inline PlantState StateOf(const Integrator& integrator) { return PlantState::Unpack(integrator.state()); }

}  // namespace isim::sim
