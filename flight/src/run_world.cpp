#include "isim/flight/run_world.hpp"

namespace isim::flight {

RunWorld MakeRunWorld(const Scenario& s, std::uint64_t seed) {
  return RunWorld{sim::TargetMotion(s.target.motion, s.target.position_ned_m, s.duration_s, seed ^ 0x7a3d1c5bULL),
                  sim::WindModel(s.wind.velocity_ned_mps, s.wind.gust, seed ^ 0x51f0e2a9ULL)};
}

}  // namespace isim::flight
