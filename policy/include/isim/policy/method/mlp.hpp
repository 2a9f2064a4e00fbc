// A feed-forward network (the policy c_theta of the paper) and its Eigen evaluator.
//
// Forward pass, in physical units:
//   z_0 = (x - input_offset) ./ input_scale
//   z_l = act(W_l z_{l-1} + b_l)        for the hidden layers
//   y_n = W_L z_{L-1} + b_L             (linear output layer)
//   y   = output_offset + output_scale .* y_n
// No LibTorch here: this runs on the simulator's hot path (isim_nn).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json_fwd.hpp>

namespace isim::policy::method {

struct MlpLayer {
  Eigen::MatrixXd weight;  // out x in
  Eigen::VectorXd bias;    // out
};

// Architecture, weights and normalisation of one network. Everything needed to evaluate it.
struct MlpSpec {
  std::string name;                       // e.g. "x" (the axis it commands)
  std::vector<std::string> input_names;   // state names with units, e.g. "c_z_m"
  std::vector<std::string> output_names;  // input names of the problem, e.g. "v_x_mps"
  std::string activation = "tanh";        // hidden-layer activation: "tanh"
  std::vector<MlpLayer> layers;           // hidden layers then the linear output layer
  Eigen::VectorXd input_offset, input_scale;    // per input; scale > 0
  Eigen::VectorXd output_offset, output_scale;  // per output; scale > 0

  int input_dim() const { return static_cast<int>(input_offset.size()); }
  int output_dim() const { return static_cast<int>(output_offset.size()); }
  std::vector<int> hidden_sizes() const;
};

// Checks shapes, finiteness and positive scales; throws isim::InputError naming `source`.
void ValidateMlpSpec(const MlpSpec& spec, const std::string& source);

// JSON form used inside policy files (see policy_file.hpp). FromJson validates; `key` is where
// the network sits in its file ("networks.x"), for messages naming a bad entry's full key.
nlohmann::json MlpSpecToJson(const MlpSpec& spec);
MlpSpec MlpSpecFromJson(const nlohmann::json& j, const std::string& source, const std::string& key = "");

// Evaluates an MlpSpec with Eigen. Holds scratch space, so one instance per thread. The
// paper's architecture (3 inputs, three hidden layers of 16, 1 output) has a fixed-size path
// for single evaluations (Eval1): no heap, no dynamic loops.
class MlpEvaluator {
 public:
  explicit MlpEvaluator(MlpSpec spec);
  ~MlpEvaluator();
  MlpEvaluator(MlpEvaluator&&) noexcept;

  const MlpSpec& spec() const { return spec_; }

  // One input vector (input_dim) -> output vector (output_dim), physical units.
  Eigen::VectorXd Eval(const Eigen::Ref<const Eigen::VectorXd>& x);
  // A network with one output: x holds input_dim values. Allocation-free.
  double Eval1(const double* x);
  // Columns are samples: inputs (input_dim x N) -> outputs (output_dim x N).
  Eigen::MatrixXd EvalBatch(const Eigen::Ref<const Eigen::MatrixXd>& x) const;

 private:
  struct Fixed;  // the paper's 3-16-16-16-1 shape in fixed-size matrices
  MlpSpec spec_;
  std::vector<Eigen::VectorXd> scratch_;
  std::unique_ptr<Fixed> fixed_;
};

}  // namespace isim::policy::method
