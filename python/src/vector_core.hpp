// N EnvCores stepped together on worker threads (interceptsim.VectorInterceptEnv): one call
// steps every environment, each on a fixed thread (environment i on thread i mod T), and
// resets an environment whose episode ended at once (Gymnasium's same-step autoreset: its final
// observation and info are kept beside, its row and info are the next episode's first). The environments are independent, so the results do not depend on the thread count:
// environment i equals an InterceptEnv reset with seed + i and given the same actions.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include "env_core.hpp"

namespace isim::python {

// T threads that run one job together, each on its share, the calling thread as worker 0.
class ForkJoin {
 public:
  explicit ForkJoin(int threads);
  ~ForkJoin();
  int threads() const { return static_cast<int>(workers_.size()) + 1; }
  // Runs job(w) for w = 0 .. threads-1 (w = 0 on the caller) and waits for all; rethrows the
  // first exception a worker raised.
  void Run(const std::function<void(int)>& job);

 private:
  void Work(int w);
  std::vector<std::thread> workers_;
  std::mutex mu_;
  std::condition_variable start_cv_, done_cv_;
  const std::function<void(int)>* job_ = nullptr;
  std::uint64_t generation_ = 0;
  int pending_ = 0;
  bool stop_ = false;
  std::exception_ptr error_;
};

class VectorCore {
 public:
  // action_normalized, when set, replaces the scenario's rl.action.normalized.
  VectorCore(const std::string& scenario_path, int num_envs, int threads,
             std::optional<bool> action_normalized = std::nullopt);
  int num_envs() const { return static_cast<int>(envs_.size()); }
  int threads() const { return pool_.threads(); }
  EnvCore& env(int i) { return *envs_[i]; }

  // Resets every environment (environment i with seed + i when seeded); obs: num_envs × O.
  void Reset(std::optional<std::uint64_t> seed, double* obs, std::vector<StepInfo>* infos);
  // Steps every environment with its row of `actions` (num_envs × A). An environment whose
  // episode ended (terminated[i] || truncated[i]) is reset within the step: its row of `obs` is
  // the new episode's first observation and infos[i] that reset's info; the ended episode's
  // last observation is its row of `final_obs` and final_infos[i] the info of the step that
  // ended it. Other environments: infos[i] is their step's info (final_infos[i] untouched).
  void Step(const double* actions, double* obs, double* rewards, bool* terminated, bool* truncated,
            double* final_obs, std::vector<StepInfo>* infos, std::vector<StepInfo>* final_infos);
  // The scenario policy's action in every environment (num_envs × A; zeros for one whose episode
  // is not running), each computed on its environment's worker thread when there are at least
  // kPoolMinEnvs environments, else all on the calling thread (the same numbers).
  void PolicyActions(double* out);
  static constexpr int kPoolMinEnvs = 32;

 private:
  std::vector<std::unique_ptr<EnvCore>> envs_;
  ForkJoin pool_;
};

}  // namespace isim::python
