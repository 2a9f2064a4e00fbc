#include "vector_core.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace isim::python {

ForkJoin::ForkJoin(int threads) {
  if (threads < 1) throw std::invalid_argument("threads must be >= 1, got " + std::to_string(threads));
  for (int w = 1; w < threads; ++w) workers_.emplace_back([this, w] { Work(w); });
}

ForkJoin::~ForkJoin() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    stop_ = true;
  }
  start_cv_.notify_all();
  for (auto& t : workers_) t.join();
}

void ForkJoin::Work(int w) {
  std::uint64_t seen = 0;
  for (;;) {
    const std::function<void(int)>* job;
    {
      std::unique_lock<std::mutex> lock(mu_);
      start_cv_.wait(lock, [&] { return stop_ || generation_ != seen; });
      if (stop_) return;
      seen = generation_;
      job = job_;
    }
    std::exception_ptr err;
    try {
      (*job)(w);
    } catch (...) {
      err = std::current_exception();
    }
    std::lock_guard<std::mutex> lock(mu_);
    if (err && !error_) error_ = err;
    if (--pending_ == 0) done_cv_.notify_one();
  }
}

void ForkJoin::Run(const std::function<void(int)>& job) {
  {
    std::lock_guard<std::mutex> lock(mu_);
    job_ = &job;
    pending_ = static_cast<int>(workers_.size());
    error_ = nullptr;
    ++generation_;
  }
  start_cv_.notify_all();
  std::exception_ptr err;
  try {
    job(0);
  } catch (...) {
    err = std::current_exception();
  }
  std::unique_lock<std::mutex> lock(mu_);
  done_cv_.wait(lock, [&] { return pending_ == 0; });
  if (!err) err = error_;
  if (err) std::rethrow_exception(err);
}

VectorCore::VectorCore(const std::string& scenario_path, int num_envs, int threads,
                       std::optional<bool> action_normalized)
    : pool_(std::max(1, std::min(threads, num_envs))) {
  if (num_envs < 1) throw std::invalid_argument("num_envs must be >= 1, got " + std::to_string(num_envs));
  if (threads < 1) throw std::invalid_argument("threads must be >= 1, got " + std::to_string(threads));
  const scenarios::ScenarioFile file = scenarios::LoadScenarioFile(scenario_path);
  for (int i = 0; i < num_envs; ++i) envs_.push_back(std::make_unique<EnvCore>(file, action_normalized));
}

void VectorCore::Reset(std::optional<std::uint64_t> seed, double* obs, std::vector<StepInfo>* infos) {
  const int n = num_envs(), T = threads(), O = envs_[0]->observation_size();
  infos->assign(n, StepInfo{});
  pool_.Run([&](int w) {
    for (int i = w; i < n; i += T) {
      std::optional<std::uint64_t> s;
      if (seed) s = *seed + static_cast<std::uint64_t>(i);
      (*infos)[i] = envs_[i]->Reset(s, obs + static_cast<std::size_t>(i) * O);
    }
  });
}

void VectorCore::Step(const double* actions, double* obs, double* rewards, bool* terminated, bool* truncated,
                      double* final_obs, std::vector<StepInfo>* infos, std::vector<StepInfo>* final_infos) {
  const int n = num_envs(), T = threads(), O = envs_[0]->observation_size(), A = envs_[0]->action_size();
  // Every action checked before any environment moves, so that a bad one changes nothing.
  for (int i = 0; i < n * A; ++i)
    if (!std::isfinite(actions[i]))
      throw std::invalid_argument("actions[" + std::to_string(i / A) + ", " + std::to_string(i % A) +
                                  "] is not finite: actions must be finite");
  infos->assign(n, StepInfo{});
  final_infos->assign(n, StepInfo{});
  pool_.Run([&](int w) {
    for (int i = w; i < n; i += T) {
      double* o = obs + static_cast<std::size_t>(i) * O;
      StepInfo info = envs_[i]->Step(actions + static_cast<std::size_t>(i) * A, o);
      rewards[i] = info.reward;
      terminated[i] = info.terminated;
      truncated[i] = info.truncated;
      if (info.terminated || info.truncated) {
        std::copy(o, o + O, final_obs + static_cast<std::size_t>(i) * O);
        (*final_infos)[i] = std::move(info);
        (*infos)[i] = envs_[i]->Reset(std::nullopt, o);
      } else {
        (*infos)[i] = std::move(info);
      }
    }
  });
}

void VectorCore::PolicyActions(double* out) {
  const int n = num_envs(), T = threads(), A = envs_[0]->action_size();
  // A policy's action costs ~1 µs and waking the workers ~15-20 µs: below kPoolMinEnvs the
  // calling thread does them all (measured in docs/performance.md). Same numbers either way.
  const int stride = n >= kPoolMinEnvs ? T : 1;
  const auto job = [&](int w) {
    for (int i = w; i < n; i += stride) envs_[i]->ScenarioPolicyActionOrZeros(out + static_cast<std::size_t>(i) * A);
  };
  if (stride == 1)
    job(0);
  else
    pool_.Run(job);
}

}  // namespace isim::python
