// One run of a campaign: its RunSpec in, its RunRecord (one row of runs.csv) out, and what
// kind of ending makes a run not count. The batch runner that flies them all is in batch.hpp.
#pragma once

#include <string>

#include "isim/flight/fly.hpp"
#include "isim/scenarios/campaign_spec.hpp"
#include "isim/scenarios/scenario.hpp"

namespace isim::campaign {

using scenarios::CampaignSpec;
using scenarios::RunSpec;
using scenarios::Scenario;

// What one run produced (one row of runs.csv).
struct RunRecord {
  RunSpec spec;
  sim::TerminationReason termination = sim::TerminationReason::kCompleted;
  std::string message;
  flight::InterceptSummary intercept;
  double t_end_s = 0.0;
  double max_tilt_deg = 0.0;
  std::string trace_csv;        // the policy trace (PolicyTraceCsv), when asked for
};

// Flies one run of the campaign; `with_trace` also records its policy trace.
RunRecord FlyRun(const Scenario& base, const CampaignSpec& c, const RunSpec& r, bool with_trace = false);

}  // namespace isim::campaign
