// Per-call cost of the plug-in policies (not a test): the example .so plug-in through the C ABI
// and the same law as a TorchScript module (float64 and float32).
//   bench_policy_plugins [--benchmark_filter=...]
#include <benchmark/benchmark.h>

#include <filesystem>
#include <string>

#include "isim/policy/plugin_policy.hpp"
#include "isim/policy/torchscript_policy.hpp"
#include "tiny_modules.hpp"

namespace isim::policy {
namespace {

Observation Obs() {
  Observation o;
  o.target_valid = true;
  o.target_age_s = 0.02;
  o.p_bar = {0.1, -0.05};
  o.p_px = o.p_bar * o.focal_px;
  o.forward_speed_cmd_mps = 15;
  return o;
}

void Run(benchmark::State& state, Policy* p) {
  Observation o = Obs();
  for (auto _ : state) {
    o.t_s += 1.0 / 30;
    benchmark::DoNotOptimize(p->Act(o));
  }
}

void BM_SharedLibraryPlugin(benchmark::State& state) {
  auto p = MakePluginPolicy({ISIM_EXAMPLE_PLUGIN, ""}, "");
  Run(state, p.get());
}
BENCHMARK(BM_SharedLibraryPlugin);

void BM_TorchScript(benchmark::State& state, const char* dtype) {
  const std::string pt =
      (std::filesystem::temp_directory_path() / "isim_bench_tiny_pursuit.pt").string();
  testing::SaveTinyPursuit(pt);
  auto p = MakeTorchScriptPolicy({pt, dtype}, "");
  Run(state, p.get());
}
BENCHMARK_CAPTURE(BM_TorchScript, float64, "float64");
BENCHMARK_CAPTURE(BM_TorchScript, float32, "float32");

// The observation-vector conversion alone (part of every TorchScript call).
void BM_ObservationVector(benchmark::State& state) {
  const Observation o = Obs();
  for (auto _ : state) benchmark::DoNotOptimize(ObservationVector(o));
}
BENCHMARK(BM_ObservationVector);

}  // namespace
}  // namespace isim::policy

BENCHMARK_MAIN();
