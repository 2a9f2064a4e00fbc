// The files of a batch (private to campaign/): its inputs read from the scenario file, what a
// previous, interrupted campaign in DIR left (for --resume), and the outputs it creates.
#pragma once

#include <fstream>
#include <string>
#include <vector>

#include "isim/campaign/campaign.hpp"

namespace isim::campaign {

// Everything a rank needs to fly runs, read from the scenario file.
struct BatchInputs {
  Scenario base;
  CampaignSpec c;
  std::string header;  // of runs.csv
  double radii = 0.0;  // target radius + vehicle collision radius (m)
};

// Loads and validates the scenario, its campaign section and the first run's policy; throws
// InputError for bad input.
BatchInputs LoadInputs(const BatchOptions& o);

// What a previous, interrupted campaign in DIR left: the runs still to do and its complete rows.
struct Previous {
  std::vector<int> pending;
  std::string kept;  // header + complete rows; empty for a fresh campaign
};

// The previous campaign in DIR (nothing for a fresh one). Throws InputError when runs.csv exists
// without --resume, or when DIR holds another campaign (its scenario.resolved.yaml or columns
// differ); rows after a damaged or cut one are redone.
Previous ReadPrevious(const BatchOptions& o, const BatchInputs& in);

// Creates DIR, scenario.resolved.yaml and runs.csv (the kept prefix rewritten whole, which drops
// a cut last row); returns runs.csv open for appending.
std::ofstream CreateOutputs(const BatchOptions& o, const BatchInputs& in, const Previous& prev);

}  // namespace isim::campaign
