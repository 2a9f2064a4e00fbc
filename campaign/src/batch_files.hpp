// The files of a batch (private to campaign/): its inputs read from the scenario file, what a
// previous, interrupted campaign in DIR left (for --resume), and the outputs it creates.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "isim/base/atomic_file.hpp"
#include "isim/campaign/batch.hpp"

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

// What a previous, interrupted campaign in DIR left: the runs still to fly, the runs the process
// died in (crash journal) that have no row yet, and its complete rows.
struct Previous {
  std::vector<int> pending;                  // to fly, in run order
  std::vector<std::pair<int, int>> crashed;  // (run, signal), in run order; none of them pending
  std::string kept;                          // header + complete rows; empty for a fresh campaign
};

// The previous campaign in DIR (nothing for a fresh one). Throws InputError when runs.csv exists
// without --resume, or when DIR holds another campaign (its scenario.resolved.yaml or columns
// differ); rows after a damaged or cut one are redone. A run without a row that the crash
// journal (DIR/crashes.log) names goes to `crashed` instead of `pending`.
Previous ReadPrevious(const BatchOptions& o, const BatchInputs& in);

// Creates DIR, scenario.resolved.yaml and runs.csv (the kept prefix rewritten whole, which drops
// a cut last row); removes the temporary files of writes a killed batch left unfinished, and the
// crash journal of an earlier campaign when this one starts afresh; returns runs.csv open for
// appending (whole rows: AppendFile).
AppendFile CreateOutputs(const BatchOptions& o, const BatchInputs& in, const Previous& prev);

// DIR/crashes.log.
std::string CrashJournalPath(const std::string& out_dir);

}  // namespace isim::campaign
