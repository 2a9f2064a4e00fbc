// Monte-Carlo campaigns: the batch runner that flies every run of a scenario's campaign (see
// isim/scenarios/campaign_spec.hpp) on J threads (of each MPI rank) and writes DIR/runs.csv
// (append + flush, in run order, resumable), DIR/summary.json, DIR/scenario.resolved.yaml and
// DIR/traces/run_NNNNN.csv (each run's policy trace, written before its row).
#pragma once

#include <memory>
#include <string>

#include "isim/campaign/run_one.hpp"

namespace isim::campaign {

struct BatchOptions {
  std::string scenario_path;
  std::string out_dir;
  int runs_override = 0;        // > 0: replaces campaign.runs
  int jobs = 0;                 // worker threads (per MPI rank); 0: the CPUs this process may use
  bool resume = false;
  bool progress = true;         // progress on stderr
  bool traces = true;           // write DIR/traces/run_NNNNN.csv (policy ticks) per run
  std::string policy_override;  // non-empty: fly this policy file instead (scenarios::OverridePolicy)
};

struct CampaignSummary {
  int runs = 0;        // rows of runs.csv
  int valid_runs = 0;  // runs - run_errors: the success rate's denominator
  int run_errors = 0;
  int hits = 0;
  double success_rate = 0.0, ci95_lo = 0.0, ci95_hi = 0.0;  // over valid runs
  std::string first_run_error;  // "run N: termination: message" of the first run error

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("runs", &runs);
    a->Visit("valid_runs", &valid_runs);
    a->Visit("run_errors", &run_errors);
    a->Visit("hits", &hits);
    a->Visit("success_rate", &success_rate, Bounds::AnyOrNaN());
    Eigen::Vector2d ci95(ci95_lo, ci95_hi);  // Wilson, as summary.json's success_rate_ci95
    a->Visit("success_rate_ci95", &ci95, Bounds::AnyOrNaN());
    ci95_lo = ci95.x();
    ci95_hi = ci95.y();
    a->Visit("first_run_error", &first_run_error);
  }
};

// Runs (or resumes) a campaign in this process alone. Throws InputError for bad input before
// anything is written.
CampaignSummary RunBatch(const BatchOptions& options);

class BatchComm;  // the transport between the processes (private to campaign/)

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

}  // namespace isim::campaign
