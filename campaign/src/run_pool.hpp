// The worker threads of one process of a campaign (private to campaign/).
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <system_error>
#include <thread>
#include <vector>

#include "batch_files.hpp"
#include "crash_journal.hpp"
#include "isim/base/fault_point.hpp"
#include "isim/campaign/run_one.hpp"
#include "isim/flight/renderer_cache.hpp"

namespace isim::campaign {

// The CPUs this process may run on (its affinity: taskset, cgroups, an MPI rank's binding).
int UsableCpus();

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
      const flight::RendererCacheScope reuse_renderers;  // rendered-sensor runs share this thread's renderer
      const SignalStack signal_stack;                    // a run's stack overflow reaches the crash journal
      for (;;) {
        const std::size_t k = next_.fetch_add(1);
        if (k >= runs.size() || stop_) return;
        const RunInFlight in_flight(runs[k]);  // named in the crash journal if the process dies now
        fault::Hit("run");                     // test-only (ISIM_FAULT=run:N)
        RunRecord r = FlyRun(in.base, in.c, scenarios::PlanRun(in.c, runs[k]), traces);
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

}  // namespace isim::campaign
