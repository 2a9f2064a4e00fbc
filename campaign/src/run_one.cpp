// One run of a campaign (RunSpec -> RunRecord) and where its trace goes.
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "isim/campaign/batch.hpp"
#include "isim/flight/fly.hpp"

namespace isim::campaign {

namespace fs = std::filesystem;

RunRecord FlyRun(const Scenario& base, const CampaignSpec& c, const RunSpec& spec, bool with_trace) {
  RunRecord rec;
  rec.spec = spec;
  try {
    const Scenario s = scenarios::ScenarioForRun(base, c, spec);
    flight::PolicyTrace trace;
    flight::FlyRecord record;
    record.intercept = &rec.intercept;
    if (with_trace && s.policy.present()) record.policy_trace = &trace;
    const sim::RunResult r = flight::FlyScenario(s, spec.seed, record);
    if (record.policy_trace) rec.trace_csv = flight::PolicyTraceCsv(trace, s.sensor.tracker.enabled);
    rec.termination = r.termination;
    rec.message = r.message;
    rec.t_end_s = r.t_end_s;
    rec.max_tilt_deg = r.max_tilt_rad * 180.0 / M_PI;
  } catch (const std::exception& e) {
    // One run's failure is recorded; the campaign goes on.
    rec.termination = sim::TerminationReason::kRunError;
    rec.message = e.what();
  } catch (...) {
    rec.termination = sim::TerminationReason::kRunError;
    rec.message = "unknown exception";
  }
  return rec;
}

std::string TracePath(const std::string& out_dir, int run) {
  char name[32];
  std::snprintf(name, sizeof name, "run_%05d.csv", run);
  return (fs::path(out_dir) / "traces" / name).string();
}

}  // namespace isim::campaign
