// Tiny TorchScript modules scripted from C++ and saved to the test temp dir, for the
// TorchScript policy tests and benchmark (no Python needed).
#pragma once

#include <torch/script.h>

#include <string>

namespace isim::policy::testing {

// The example plug-in's law (policy/examples/example_plugin.c) on the observation vector:
// pursuit at the commanded speed plus ω_y = k p_x; straight ahead when the target is invalid.
// Indices: 1 valid, 3/4 p̄, 5 p_x, 24 forward speed. Works in float64 and float32.
inline std::string SaveTinyPursuit(const std::string& file, double k = 0.002) {
  torch::jit::Module m("TinyPursuit");
  m.register_attribute("k", c10::FloatType::get(), k);
  m.define(R"(
def forward(self, x):
    s = x[24]
    if bool(x[1] > 0.5):
        n = torch.sqrt(x[3] * x[3] + x[4] * x[4] + 1.0)
        return torch.stack([s * x[3] / n, s * x[4] / n, s / n, self.k * x[5]])
    z = torch.zeros_like(s)
    return torch.stack([z, z, s, z])
)");
  m.save(file);
  return file;
}

// Returns 3 values instead of 4.
inline std::string SaveWrongShape(const std::string& file) {
  torch::jit::Module m("WrongShape");
  m.define(R"(
def forward(self, x):
    return x[0:3]
)");
  m.save(file);
  return file;
}

// reset(seed) stores the seed; forward returns [seed, 0, 0, 0].
inline std::string SaveSeedEcho(const std::string& file) {
  torch::jit::Module m("SeedEcho");
  m.register_attribute("seed", c10::IntType::get(), int64_t{-1});
  m.define(R"(
def reset(self, seed: int):
    self.seed = seed

def forward(self, x):
    y = torch.zeros_like(x[0:4])
    y[0] = float(self.seed)
    return y
)");
  m.save(file);
  return file;
}

}  // namespace isim::policy::testing
