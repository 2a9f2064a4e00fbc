// The per-run moving world of a scenario: the target's motion and the wind, each seeded from
// the run's seed.
#pragma once

#include <cstdint>

#include "isim/scenarios/scenario.hpp"
#include "isim/sim/environment.hpp"

namespace isim::flight {

using scenarios::Scenario;

// The per-run moving world: target motion and wind, seeded from the run's seed.
struct RunWorld {
  sim::TargetMotion target;
  sim::WindModel wind;
};
RunWorld MakeRunWorld(const Scenario& s, std::uint64_t seed);

}  // namespace isim::flight
