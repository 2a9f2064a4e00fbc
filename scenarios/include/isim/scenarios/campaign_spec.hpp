// A scenario's `campaign:` section (runs, seed, distributions on any numeric field by its path)
// and the Monte-Carlo plan of each run: its seed and sampled values, and its scenario.
//
//   campaign:
//     runs: 200            # runs per grid cell
//     seed: 1
//     vary:
//       target.position_ned_m[1]: {uniform: [-8, 8]}
//       camera.latency_s: {normal: [0.05, 0.01]}
//       policy.type: ...   (numeric fields only)
//       initial.position_ned_m[2]: {choice: [-8, -10, -12]}
//       target.position_ned_m[0]: {grid: [30, 40, 50]}   # a sweep: one cell per value
//
// A path names a field of the resolved scenario (every default written out): keys joined by
// '.', a sequence element as [i]. Each run's generator is seeded from (seed, run index) only,
// so results do not depend on the number of threads, the number of MPI ranks or on resuming.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "isim/scenarios/scenario.hpp"

namespace isim::scenarios {

struct Distribution {
  std::string path;             // e.g. "target.position_ned_m[1]"
  std::string kind;             // uniform | normal | choice | grid
  std::vector<double> values;   // uniform: lo, hi; normal: mean, sd; choice/grid: the values
};

struct CampaignSpec {
  int runs = 1;                 // per grid cell
  std::uint64_t seed = 1;
  std::vector<Distribution> vary;
  int cells() const;            // product of the grid sizes (1 without grids)
  int total_runs() const { return runs * cells(); }
};

// One run of a campaign.
struct RunSpec {
  int index = 0;                // 0-based run number
  int cell = 0;                 // grid cell
  std::uint64_t seed = 0;       // the run's own seed (sensor noise, policy)
  std::vector<double> values;   // one per CampaignSpec::vary entry
};

// Reads and validates the campaign section of `root` against the base scenario (unknown or
// non-numeric paths, low > high, sd < 0, empty lists: InputError naming file, line and key).
CampaignSpec LoadCampaign(const YAML::Node& root, const std::string& path, const Scenario& base);

// The run's sampled values, from (seed, index) alone.
RunSpec PlanRun(const CampaignSpec& c, int index);

// The scenario of one run: the base scenario resolved, with the run's values set.
Scenario ScenarioForRun(const Scenario& base, const CampaignSpec& c, const RunSpec& r);

}  // namespace isim::scenarios
