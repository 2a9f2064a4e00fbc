// The batch runner: the protocol between the ranks of a campaign (validation on rank 0, the
// split of the runs to do, the runs on J worker threads of each rank, the in-order writer of
// runs.csv and the traces on rank 0) and the processes it runs on.
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <functional>
#include <iostream>
#include <optional>

#include "batch_comm.hpp"
#include "batch_files.hpp"
#include "batch_messages.hpp"
#include "campaign_summary.hpp"
#include "crash_journal.hpp"
#include "directory_lock.hpp"
#include "isim/base/atomic_file.hpp"
#include "isim/base/errors.hpp"
#include "isim/campaign/batch.hpp"
#include "isim/base/module_loader.hpp"
#include "isim/base/progress_line.hpp"
#include "run_pool.hpp"
#include "runs_csv.hpp"

namespace isim::campaign {

namespace {

// Rank r's share of the runs to do: every size-th, starting at the r-th.
std::vector<int> Share(const std::vector<int>& pending, int rank, int size) {
  std::vector<int> mine;
  for (std::size_t k = rank; k < pending.size(); k += size) mine.push_back(pending[k]);
  return mine;
}

// Rank 0: writes every run to do in run order, its own (from `pool`) and those of the other
// ranks (each rank's arrive in its order), and the rows of the runs the process died in before
// (prev.crashed, flown by no rank): the trace file (written whole, then renamed into place),
// then the row (one append). A failed write stops the batch with runs.csv ending in a whole row.
void WriteRunsInOrder(const BatchOptions& o, const BatchInputs& in, const Previous& prev, RunPool& pool,
                      BatchComm& comm, AppendFile& csv) {
  const std::vector<int>& pending = prev.pending;
  const auto& crashed = prev.crashed;
  const int size = comm.size();
  const std::size_t todo = pending.size() + crashed.size();
  ProgressLine progress(o.progress, "batch", "runs", in.c.total_runs(), todo);
  std::size_t k = 0, c = 0;  // the next of pending, of crashed
  for (std::size_t n = 0; n < todo; ++n) {
    int run;
    std::string row, trace;
    if (c < crashed.size() && (k == pending.size() || crashed[c].first < pending[k])) {
      run = crashed[c].first;
      row = CsvRow(CrashedRunRecord(scenarios::PlanRun(in.c, run), crashed[c].second));
      ++c;
      // Its row says it has no trace: none from an earlier attempt may stay.
      std::error_code ec;
      std::filesystem::remove(TracePath(o.out_dir, run), ec);
    } else if (const int owner = static_cast<int>(k % size); owner == 0) {
      run = pending[k];
      RunRecord r = pool.Take(k / size);
      row = CsvRow(r);
      trace = std::move(r.trace_csv);
      ++k;
    } else {
      run = pending[k];
      const std::string msg = comm.Receive(owner);
      Unpacker u(msg);
      const long long index = u.Int();
      ISIM_CHECK(index == run, "rank " + std::to_string(owner) + " sent run " + std::to_string(index) +
                                   " instead of " + std::to_string(run));
      row = u.Str();
      trace = u.Str();
      ++k;
    }
    try {
      // The trace first: a row in runs.csv implies its trace file is complete.
      if (!trace.empty()) WriteFileAtomic(TracePath(o.out_dir, run), trace);
      csv.Append(row, "the row of run " + std::to_string(run));
    } catch (const std::exception& e) {
      throw std::runtime_error(std::string(e.what()) + "; runs.csv holds whole rows only: once the cause (a full " +
                               "disk?) is fixed, --resume continues the campaign");
    }
    progress.Done(n);
  }
}

// The other ranks: sends each run of `share` to rank 0 as it finishes, in order.
void SendRuns(const std::vector<int>& share, RunPool& pool, BatchComm& comm) {
  for (std::size_t j = 0; j < share.size(); ++j) {
    RunRecord r = pool.Take(j, [&] { comm.Progress(); });
    comm.Post(Packer().Int(share[j]).Str(CsvRow(r)).Str(r.trace_csv).take());
  }
  comm.Drain();
}

CampaignSummary RunBatchOn(const BatchOptions& o, BatchComm& comm) {
  const int rank = comm.rank(), size = comm.size();
  const bool many = size > 1;

  // 1. Rank 0 loads and validates everything, and reads a previous runs.csv, before anything is
  // written; the other ranks wait for its word.
  std::optional<BatchInputs> in;
  Previous prev;
  std::optional<DirectoryLock> lock;  // rank 0, the only writer, for the whole batch
  std::exception_ptr error;
  if (rank == 0) {
    try {
      in = LoadInputs(o);
      // The inputs are valid: DIR may be created now. runs.csv is read under the lock, so a
      // batch that finished meanwhile is seen (and never overwritten).
      EnsureDirectory(o.out_dir);
      lock.emplace(o.out_dir);
      prev = ReadPrevious(o, *in);
    } catch (...) {
      error = std::current_exception();
    }
  }
  std::string header;
  int total = 0;
  if (many) {
    std::string word;
    if (rank == 0) {
      Packer p;
      p.Str(Pack(error ? StatusOf(error) : Status{}));
      if (!error) {
        p.Str(in->header).Int(in->c.total_runs());
        PackRuns(&p, prev.pending);
      }
      word = p.take();
    }
    comm.Broadcast(&word);
    if (rank != 0) {
      Unpacker u(word);
      const std::string st = u.Str();
      Unpacker us(st);
      const Status s = UnpackStatus(us);
      if (s.code) Throw(s);
      header = u.Str();
      total = static_cast<int>(u.Int());
      prev.pending = UnpackRuns(u);
    }
  }
  if (error) std::rethrow_exception(error);

  // 2. The other ranks load the scenario themselves (from a file system they share with rank 0);
  // when all did, rank 0 creates the output files. Every rank learns the outcome.
  Status mine;
  if (rank != 0) {
    try {
      in = LoadInputs(o);
      if (in->header != header || in->c.total_runs() != total)
        throw InputError(o.scenario_path + ": this rank's copy of the scenario differs from rank 0's");
    } catch (...) {
      mine = StatusOf(std::current_exception());
    }
  }
  const std::vector<std::string> all = many ? comm.Gather(Pack(mine)) : std::vector<std::string>{};
  std::optional<AppendFile> csv;
  Status outcome;
  if (rank == 0) {
    for (int r = 1; r < static_cast<int>(all.size()) && !outcome.code; ++r) {
      Unpacker u(all[r]);
      const Status s = UnpackStatus(u);
      if (s.code) outcome = {s.code, "rank " + std::to_string(r) + ": " + s.message};
    }
    if (!outcome.code) {
      try {
        csv.emplace(CreateOutputs(o, *in, prev));
      } catch (...) {
        error = std::current_exception();
        outcome = StatusOf(error);
      }
    }
  }
  if (many) {
    std::string word = rank == 0 ? Pack(outcome) : std::string();
    comm.Broadcast(&word);
    Unpacker u(word);
    outcome = UnpackStatus(u);
  }
  if (error) std::rethrow_exception(error);
  if (outcome.code) Throw(outcome);

  // 3. Each rank flies its share on its threads; rank 0 writes every run in run order, so
  // runs.csv is the same for any number of ranks and threads.
  try {
    const std::vector<int>& pending = prev.pending;
    const std::vector<int> share = Share(pending, rank, size);
    const int jobs = o.jobs > 0 ? o.jobs : UsableCpus();
    CampaignSummary sum;
    {
      // Rank 0 owns DIR: a run during which this process dies of a fatal signal (a crashing
      // plug-in) is named in DIR/crashes.log, and --resume records it instead of flying it.
      std::optional<CrashJournal> journal;
      if (rank == 0) journal.emplace(CrashJournalPath(o.out_dir));
      RunPool pool(*in, share, jobs, o.traces);
      if (rank == 0) WriteRunsInOrder(o, *in, prev, pool, comm, *csv);
      else SendRuns(share, pool, comm);
    }
    if (rank == 0) {
      csv->Close();
      // 4. The summary, from runs.csv itself (also the rows of a resumed campaign).
      sum = WriteCampaignSummary(o.out_dir, in->base, in->c, in->radii);
    }
    return sum;
  } catch (const std::exception& e) {
    if (!many) throw;
    // The other ranks may be waiting on this one: end them all.
    std::cerr << "interceptsim: failure: rank " << rank << ": " << e.what() << std::endl;
    comm.Abort(1);
    std::_Exit(1);  // not reached
  }
}

// The number of ranks an MPI launcher started (mpirun, srun with PMI); 0 when none did.
int LauncherRanks() {
  for (const char* var : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"})
    if (const char* v = std::getenv(var)) return std::max(1, std::atoi(v));
  return std::getenv("PMIX_RANK") ? 1 : 0;
}

}  // namespace

BatchProcesses::BatchProcesses() {
  // Without a launcher no MPI at all: a singleton MPI_Init costs ~0.6 s (Open MPI starts a daemon).
#ifdef ISIM_WITH_MPI
  if (LauncherRanks() > 0)
    comm_ = static_cast<const MpiModule*>(LoadModule("isim_mpi", "campaigns on MPI ranks (Open MPI)"))->MakeComm();
#else
  if (const int n = LauncherRanks(); n > 1)
    throw InputError("started as one of " + std::to_string(n) +
                     " MPI ranks, but this interceptsim was built without MPI (configure with -DISIM_WITH_MPI=ON)");
#endif
  if (!comm_) comm_ = std::make_unique<BatchComm>();
}

BatchProcesses::~BatchProcesses() = default;

int BatchProcesses::rank() const { return comm_->rank(); }
int BatchProcesses::size() const { return comm_->size(); }

CampaignSummary RunBatch(const BatchOptions& options, BatchProcesses& procs) {
  return RunBatchOn(options, procs.comm());
}

CampaignSummary RunBatch(const BatchOptions& options) {
  BatchComm alone;
  return RunBatchOn(options, alone);
}

}  // namespace isim::campaign
