// Monte-Carlo campaigns: a scenario's `campaign:` section (runs, seed, distributions on any
// numeric field by its path), the per-run plan, and the batch runner that flies every run on
// J threads (of each MPI rank) and writes DIR/runs.csv (append + flush, in run order, resumable),
// DIR/summary.json, DIR/scenario.resolved.yaml and DIR/traces/run_NNNNN.csv (each run's policy
// trace, written before its row).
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
#include <memory>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "isim/scenarios/fly.hpp"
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

// What one run produced (one row of runs.csv).
struct RunRecord {
  RunSpec spec;
  std::string termination;
  std::string message;
  InterceptSummary intercept;
  double t_end_s = 0.0;
  double max_tilt_deg = 0.0;
  std::string trace_csv;        // the policy trace (PolicyTraceCsv), when asked for
};

// Flies one run of the campaign; `with_trace` also records its policy trace.
RunRecord FlyRun(const Scenario& base, const CampaignSpec& c, const RunSpec& r, bool with_trace = false);

struct BatchOptions {
  std::string scenario_path;
  std::string out_dir;
  int runs_override = 0;        // > 0: replaces campaign.runs
  int jobs = 0;                 // worker threads (per MPI rank); 0: the CPUs this process may use
  bool resume = false;
  bool progress = true;         // progress on stderr
  bool traces = true;           // write DIR/traces/run_NNNNN.csv (policy ticks) per run
};

struct CampaignSummary {
  int runs = 0, hits = 0;
  double success_rate = 0.0, ci95_lo = 0.0, ci95_hi = 0.0;
};

// Runs (or resumes) a campaign in this process alone. Throws InputError for bad input before
// anything is written.
CampaignSummary RunBatch(const BatchOptions& options);

class BatchComm;  // the transport between the processes (private to scenarios/)

// The processes one campaign runs on: this process alone, or — in a build with MPI
// (ISIM_WITH_MPI) started by an MPI launcher (mpirun, srun --mpi=pmix; told by the launcher's
// environment) — every rank of MPI_COMM_WORLD. Then the constructor initialises MPI
// (MPI_THREAD_FUNNELED) and the destructor finalises it: construct at most one per process, on
// the main thread, and keep it for the whole campaign. Throws InputError in a build without MPI
// started as several MPI ranks (each would write the same files).
class BatchProcesses {
 public:
  BatchProcesses();
  ~BatchProcesses();
  BatchProcesses(const BatchProcesses&) = delete;
  BatchProcesses& operator=(const BatchProcesses&) = delete;
  int rank() const;
  int size() const;
  bool root() const { return rank() == 0; }
  BatchComm& comm() { return *comm_; }

 private:
  std::unique_ptr<BatchComm> comm_;
};

// Runs (or resumes) a campaign on every process of `procs`, called on each of them from the
// main thread. Rank 0 validates everything and reads a previous runs.csv before anything is
// written; the runs still to do are split round-robin over the ranks, each flies its share on
// options.jobs threads and sends each finished run to rank 0, which alone writes files (rows in
// run order, so runs.csv is byte-identical to a one-process campaign) and prints progress. The
// summary is returned on rank 0 (empty elsewhere). Bad input or a failure before the split
// throws on every rank, with the same message: InputError for bad input, another std::exception
// otherwise. A failure after the split is printed by the failing rank and ends every rank with
// exit code 1 (MPI_Abort).
CampaignSummary RunBatch(const BatchOptions& options, BatchProcesses& procs);

// DIR/traces/run_NNNNN.csv of run `run`.
std::string TracePath(const std::string& out_dir, int run);

// 95 % Wilson score interval for k successes in n trials.
void WilsonInterval(int k, int n, double* lo, double* hi);

}  // namespace isim::scenarios
