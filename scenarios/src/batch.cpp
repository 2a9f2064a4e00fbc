// The batch runner: validation, --resume, the runs on J worker threads (on each MPI rank), the
// in-order writer of runs.csv and the traces, and the protocol between the ranks.
#include <fcntl.h>
#include <sched.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <iostream>
#include <mutex>
#include <optional>
#include <system_error>
#include <thread>

#include "batch_comm.hpp"
#include "campaign_summary.hpp"
#include "isim/scenarios/campaign.hpp"
#include "isim/scenarios/intercept.hpp"
#include "isim/scenarios/output.hpp"
#include "isim/scenarios/yaml_archive.hpp"
#include "isim/sim/errors.hpp"
#include "renderer_cache.hpp"
#include "runs_csv.hpp"

namespace isim::scenarios {

namespace fs = std::filesystem;

namespace {

// Length-prefixed fields in one byte string: the messages between ranks.
class Packer {
 public:
  Packer& Str(const std::string& s) {
    bytes_ += std::to_string(s.size()) + ":" + s;
    return *this;
  }
  Packer& Int(long long v) { return Str(std::to_string(v)); }
  std::string take() { return std::move(bytes_); }

 private:
  std::string bytes_;
};

class Unpacker {
 public:
  explicit Unpacker(const std::string& bytes) : b_(bytes) {}
  std::string Str() {
    const std::size_t colon = b_.find(':', pos_);
    ISIM_CHECK(colon != std::string::npos, "batch message truncated");
    const std::size_t n = std::stoull(b_.substr(pos_, colon - pos_));
    ISIM_CHECK(colon + 1 + n <= b_.size(), "batch message truncated");
    std::string s = b_.substr(colon + 1, n);
    pos_ = colon + 1 + n;
    return s;
  }
  long long Int() { return std::stoll(Str()); }

 private:
  const std::string& b_;
  std::size_t pos_ = 0;
};

// The outcome of a step on one rank: 0 ok, 1 runtime failure, 2 bad input (the CLI's codes).
struct Status {
  int code = 0;
  std::string message;
};

Status StatusOf(const std::exception_ptr& e) {
  try {
    std::rethrow_exception(e);
  } catch (const InputError& x) {
    return {2, x.what()};
  } catch (const std::exception& x) {
    return {1, x.what()};
  } catch (...) {
    return {1, "unknown exception"};
  }
}

std::string Pack(const Status& s) { return Packer().Int(s.code).Str(s.message).take(); }
Status UnpackStatus(Unpacker& u) {
  Status s;
  s.code = static_cast<int>(u.Int());
  s.message = u.Str();
  return s;
}

// Rethrows a failure another rank reported, as the same kind of exception.
[[noreturn]] void Throw(const Status& s) {
  if (s.code == 2) throw InputError(s.message);
  throw std::runtime_error(s.message);
}

// Everything a rank needs to fly runs, read from the scenario file.
struct BatchInputs {
  Scenario base;
  CampaignSpec c;
  std::string header;  // of runs.csv
  double radii = 0.0;  // target radius + vehicle collision radius (m)
};

BatchInputs LoadInputs(const BatchOptions& o) {
  const YAML::Node root = LoadYamlNode(o.scenario_path);
  BatchInputs in;
  in.base = LoadScenarioFromNode(root, o.scenario_path);
  in.c = LoadCampaign(root, o.scenario_path, in.base);
  if (o.runs_override > 0) in.c.runs = o.runs_override;
  {
    const Scenario first = ScenarioForRun(in.base, in.c, PlanRun(in.c, 0));
    if (first.policy.type != "none") (void)MakePolicy(first);  // bad policy files fail here
  }
  in.header = CsvHeader(in.c);
  in.radii = in.base.target.radius_m + in.base.vehicle.params.collision_radius_m;
  return in;
}

// What a previous, interrupted campaign in DIR left: the runs still to do and its complete rows.
struct Previous {
  std::vector<int> pending;
  std::string kept;  // header + complete rows; empty for a fresh campaign
};

// DIR/scenario.resolved.yaml of a campaign: the resolved base scenario and the campaign section
// as run (after --runs).
std::string ResolvedCampaignYaml(const BatchInputs& in) {
  YAML::Node camp;
  camp["runs"] = in.c.runs;
  camp["seed"] = in.c.seed;
  for (const auto& d : in.c.vary) camp["vary"][d.path][d.kind] = d.values;
  YAML::Node wrap;
  wrap["campaign"] = camp;
  return ResolvedScenarioYaml(in.base) + EmitYaml(wrap);
}

// An exclusive lock on the output directory for one batch (flock on the directory itself; the
// kernel drops it when the process ends, however it ends). A second batch on the same DIR,
// --resume or not, stops with InputError instead of mixing its rows into the first's. Where the
// file system cannot lock (some network file systems), the batch goes on unguarded, saying so.
class DirectoryLock {
 public:
  explicit DirectoryLock(const std::string& dir) {
    fd_ = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd_ < 0) throw std::runtime_error(dir + ": cannot open to lock it");
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      const int err = errno;
      ::close(fd_);
      fd_ = -1;
      if (err == EWOULDBLOCK)
        throw InputError(dir + ": another interceptsim batch is writing here; wait for it or "
                               "choose another --out");
      std::cerr << "batch: warning: " << dir << ": cannot lock (" << std::strerror(err)
                << "); a second batch on this directory would not be stopped\n";
    }
  }
  ~DirectoryLock() {
    if (fd_ >= 0) ::close(fd_);
  }
  DirectoryLock(const DirectoryLock&) = delete;
  DirectoryLock& operator=(const DirectoryLock&) = delete;

 private:
  int fd_ = -1;
};

Previous ReadPrevious(const BatchOptions& o, const BatchInputs& in) {
  const std::string csv_path = (fs::path(o.out_dir) / "runs.csv").string();
  const std::string resolved_path = (fs::path(o.out_dir) / "scenario.resolved.yaml").string();
  const int total = in.c.total_runs();
  std::vector<char> done(total, 0);
  Previous p;
  if (fs::exists(csv_path)) {
    if (!o.resume)
      throw InputError(csv_path + ": exists; pass --resume to continue that campaign, or choose another --out");
    // Only the same campaign may continue: same resolved scenario (files it uses included),
    // same runs, seed and distributions; otherwise rows of two campaigns would mix.
    std::ifstream prev_yaml(resolved_path, std::ios::binary);
    const std::string prev_text{std::istreambuf_iterator<char>(prev_yaml), std::istreambuf_iterator<char>()};
    if (!prev_yaml.is_open() || prev_text != ResolvedCampaignYaml(in))
      throw InputError(resolved_path + (prev_yaml.is_open() ? ": differs from" : ": missing; cannot check") +
                       " this scenario and campaign (changed scenario or vehicle file, --runs, seed or "
                       "distributions?); cannot resume, choose another --out");
    std::ifstream f(csv_path, std::ios::binary);
    std::string line;
    if (!std::getline(f, line) || line + "\n" != in.header)
      throw InputError(csv_path + ": its columns differ from this scenario's; cannot resume");
    const std::size_t columns = CsvSplit(line).size();
    p.kept = in.header;
    while (std::getline(f, line)) {
      if (f.eof()) break;  // no newline: a row cut by the interruption, redone
      const auto fields = CsvSplit(line);
      if (fields.size() != columns) break;  // a damaged row: it and the rest are redone
      int idx = -1;
      try {
        idx = std::stoi(fields.at(0));
      } catch (...) {
        break;
      }
      if (idx < 0 || idx >= total) break;
      done[idx] = 1;
      p.kept += line + "\n";
    }
  }
  for (int i = 0; i < total; ++i)
    if (!done[i]) p.pending.push_back(i);
  return p;
}

// Creates DIR, scenario.resolved.yaml and runs.csv (the kept prefix rewritten whole, which drops
// a cut last row); returns runs.csv open for appending.
std::ofstream CreateOutputs(const BatchOptions& o, const BatchInputs& in, const Previous& prev) {
  const std::string csv_path = (fs::path(o.out_dir) / "runs.csv").string();
  EnsureDirectory(o.out_dir);
  if (o.traces) EnsureDirectory((fs::path(o.out_dir) / "traces").string());
  WriteFileAtomic((fs::path(o.out_dir) / "scenario.resolved.yaml").string(), ResolvedCampaignYaml(in));
  WriteFileAtomic(csv_path, prev.kept.empty() ? in.header : prev.kept);
  std::ofstream csv(csv_path, std::ios::binary | std::ios::app);
  if (!csv) throw std::runtime_error(csv_path + ": cannot open for appending");
  return csv;
}

// The CPUs this process may run on (its affinity: taskset, cgroups, an MPI rank's binding).
int UsableCpus() {
  cpu_set_t set;
  if (sched_getaffinity(0, sizeof set, &set) == 0) return std::max(1, CPU_COUNT(&set));
  return std::max(1u, std::thread::hardware_concurrency());
}

// J threads flying `runs` (run indices); Take(k) hands over the k-th run's record.
class RunPool {
 public:
  RunPool(const BatchInputs& in, const std::vector<int>& runs, int jobs, bool traces)
      : results_(runs.size()) {
    const int n = std::min<int>(jobs, std::max<std::size_t>(1, runs.size()));
    try {
      for (int w = 0; w < n; ++w) Start(in, runs, traces);
    } catch (const std::system_error& e) {  // e.g. a process limit: stop those started, report
      stop_ = true;
      for (auto& t : threads_) t.join();
      throw std::runtime_error("cannot start " + std::to_string(n) + " worker threads (" + e.what() +
                               "); try a smaller --jobs");
    }
  }

  // Stops claiming runs (on an error) and waits for the runs in flight.
  ~RunPool() {
    stop_ = true;
    for (auto& t : threads_) t.join();
  }

  // Waits for the k-th run; `idle`, when given, is called about every millisecond meanwhile.
  RunRecord Take(std::size_t k, const std::function<void()>& idle = {}) {
    std::unique_lock<std::mutex> lock(mu_);
    while (!results_[k]) {
      if (!idle) {
        cv_.wait(lock);
        continue;
      }
      cv_.wait_for(lock, std::chrono::milliseconds(1));
      lock.unlock();
      idle();
      lock.lock();
    }
    RunRecord r = std::move(*results_[k]);
    results_[k].reset();
    return r;
  }

 private:
  void Start(const BatchInputs& in, const std::vector<int>& runs, bool traces) {
    threads_.emplace_back([this, &in, &runs, traces]() {
      const RendererCacheScope reuse_renderers;  // rendered-sensor runs share this thread's renderer
      for (;;) {
        const std::size_t k = next_.fetch_add(1);
        if (k >= runs.size() || stop_) return;
        RunRecord r = FlyRun(in.base, in.c, PlanRun(in.c, runs[k]), traces);
        {
          std::lock_guard<std::mutex> lock(mu_);
          results_[k] = std::move(r);
        }
        cv_.notify_all();
      }
    });
  }

  std::vector<std::optional<RunRecord>> results_;
  std::mutex mu_;
  std::condition_variable cv_;
  std::atomic<std::size_t> next_{0};
  std::atomic<bool> stop_{false};
  std::vector<std::thread> threads_;
};

// Progress on stderr: a bar with the rate and ETA rewritten in place on a terminal, about ten
// plain lines otherwise (logs, CI).
class ProgressLine {
 public:
  ProgressLine(bool on, int total, std::size_t todo) : on_(on), total_(total), todo_(todo) {}
  void Done(std::size_t k) {  // the k-th (0-based) of the runs to do is written
    if (!on_ || !(tty_ || (k + 1) % std::max<std::size_t>(1, todo_ / 10) == 0 || k + 1 == todo_)) return;
    const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
    const double rate = (k + 1) / std::max(el, 1e-9);
    const double eta = (todo_ - k - 1) / rate;
    const int done = total_ - static_cast<int>(todo_ - k - 1);
    char line[200];
    std::snprintf(line, sizeof line, "batch: %d/%d runs, %.1f runs/s, ETA %.0f s", done, total_, rate, eta);
    if (!tty_) {
      std::cerr << line << "\n" << std::flush;
      return;
    }
    constexpr int kWidth = 30;
    const int filled = total_ > 0 ? static_cast<int>(kWidth * static_cast<double>(done) / total_) : kWidth;
    const std::string bar = "[" + std::string(filled, '#') + std::string(kWidth - filled, '.') + "] ";
    std::cerr << "\r" << bar << line << "\x1b[K" << (k + 1 < todo_ ? "" : "\n") << std::flush;
  }

 private:
  bool on_;
  int total_;
  std::size_t todo_;
  bool tty_ = isatty(STDERR_FILENO);
  std::chrono::steady_clock::time_point t0_ = std::chrono::steady_clock::now();
};

// Rank r's share of the runs to do: every size-th, starting at the r-th.
std::vector<int> Share(const std::vector<int>& pending, int rank, int size) {
  std::vector<int> mine;
  for (std::size_t k = rank; k < pending.size(); k += size) mine.push_back(pending[k]);
  return mine;
}

// Run lists as ranges of consecutive runs (a fresh campaign is one range, a resumed one nearly so).
void PackRuns(Packer* p, const std::vector<int>& runs) {
  std::vector<std::pair<int, int>> ranges;  // (first, count)
  for (int i : runs) {
    if (!ranges.empty() && ranges.back().first + ranges.back().second == i) ++ranges.back().second;
    else ranges.push_back({i, 1});
  }
  p->Int(static_cast<long long>(ranges.size()));
  for (const auto& [first, count] : ranges) p->Int(first).Int(count);
}

std::vector<int> UnpackRuns(Unpacker& u) {
  std::vector<int> runs;
  for (long long n = u.Int(); n > 0; --n) {
    const int first = static_cast<int>(u.Int()), count = static_cast<int>(u.Int());
    for (int i = 0; i < count; ++i) runs.push_back(first + i);
  }
  return runs;
}

// Rank 0: writes every run to do in run order, its own (from `pool`) and those of the other
// ranks (each rank's arrive in its order): the trace file, then the row (append + flush).
void WriteRunsInOrder(const BatchOptions& o, const BatchInputs& in, const std::vector<int>& pending, RunPool& pool,
                      BatchComm& comm, std::ofstream& csv) {
  const int size = comm.size();
  ProgressLine progress(o.progress, in.c.total_runs(), pending.size());
  for (std::size_t k = 0; k < pending.size(); ++k) {
    std::string row, trace;
    if (const int owner = static_cast<int>(k % size); owner == 0) {
      RunRecord r = pool.Take(k / size);
      row = CsvRow(r);
      trace = std::move(r.trace_csv);
    } else {
      const std::string msg = comm.Receive(owner);
      Unpacker u(msg);
      const long long index = u.Int();
      ISIM_CHECK(index == pending[k], "rank " + std::to_string(owner) + " sent run " + std::to_string(index) +
                                          " instead of " + std::to_string(pending[k]));
      row = u.Str();
      trace = u.Str();
    }
    // The trace first: a row in runs.csv implies its trace file is complete.
    if (!trace.empty()) WriteFileAtomic(TracePath(o.out_dir, pending[k]), trace);
    csv << row;
    csv.flush();
    if (!csv) throw std::runtime_error(o.out_dir + "/runs.csv: write failed");
    progress.Done(k);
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
  std::ofstream csv;
  Status outcome;
  if (rank == 0) {
    for (int r = 1; r < static_cast<int>(all.size()) && !outcome.code; ++r) {
      Unpacker u(all[r]);
      const Status s = UnpackStatus(u);
      if (s.code) outcome = {s.code, "rank " + std::to_string(r) + ": " + s.message};
    }
    if (!outcome.code) {
      try {
        csv = CreateOutputs(o, *in, prev);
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
      RunPool pool(*in, share, jobs, o.traces);
      if (rank == 0) WriteRunsInOrder(o, *in, pending, pool, comm, csv);
      else SendRuns(share, pool, comm);
    }
    if (rank == 0) {
      csv.close();
      if (!csv) throw std::runtime_error(o.out_dir + "/runs.csv: write failed");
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

RunRecord FlyRun(const Scenario& base, const CampaignSpec& c, const RunSpec& spec, bool with_trace) {
  RunRecord rec;
  rec.spec = spec;
  try {
    const Scenario s = ScenarioForRun(base, c, spec);
    PolicyTrace trace;
    FlyRecord record;
    record.intercept = &rec.intercept;
    if (with_trace && s.policy.type != "none") record.policy_trace = &trace;
    const sim::RunResult r = FlyScenario(s, spec.seed, record);
    if (record.policy_trace) rec.trace_csv = PolicyTraceCsv(trace);
    rec.termination = r.termination;
    rec.message = r.message;
    rec.t_end_s = r.t_end_s;
    rec.max_tilt_deg = r.max_tilt_rad * 180.0 / M_PI;
  } catch (const std::exception& e) {
    // One run's failure is recorded; the campaign goes on.
    rec.termination = "run_error";
    rec.message = e.what();
  } catch (...) {
    rec.termination = "run_error";
    rec.message = "unknown exception";
  }
  return rec;
}

std::string TracePath(const std::string& out_dir, int run) {
  char name[32];
  std::snprintf(name, sizeof name, "run_%05d.csv", run);
  return (fs::path(out_dir) / "traces" / name).string();
}

BatchProcesses::BatchProcesses() {
  // Without a launcher no MPI at all: a singleton MPI_Init costs ~0.6 s (Open MPI starts a daemon).
#ifdef ISIM_WITH_MPI
  if (LauncherRanks() > 0) comm_ = MakeMpiComm();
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

}  // namespace isim::scenarios
