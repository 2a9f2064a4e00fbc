// A tanh MLP with a linear output layer, its forward pass over a batch and its backward pass:
// the small networks of the PPO fine-tuning (the paper's two axis networks, the critic), in
// float64, with the gradients PyTorch's autograd computes for nn.Linear / nn.Tanh layers.
// Batches are columns: X is (inputs x rows).
#pragma once

#include <vector>

#include <Eigen/Core>

namespace isim::rl {

struct MlpLayer {
  Eigen::MatrixXd weight;  // out x in (nn.Linear's layout)
  Eigen::VectorXd bias;    // out
};

struct Mlp {
  std::vector<MlpLayer> layers;  // tanh after every layer but the last
  Eigen::Index inputs() const { return layers.front().weight.cols(); }
  Eigen::Index outputs() const { return layers.back().weight.rows(); }
};

// The activations of one forward pass: a[0] is the input, a[l + 1] layer l's output (after its
// tanh, except for the last layer).
struct MlpActivations {
  std::vector<Eigen::MatrixXd> a;
};

// out (outputs x rows) = the network on X; the activations are kept in *acts.
const Eigen::MatrixXd& Forward(const Mlp& net, const Eigen::MatrixXd& X, MlpActivations* acts);

// Adds to *grad (shaped like net, zeroed by the caller) the gradient of a loss whose gradient
// with respect to the network's output is d_out (outputs x rows), given that pass's activations.
void Backward(const Mlp& net, const MlpActivations& acts, const Eigen::MatrixXd& d_out, Mlp* grad);

// A network shaped like `net`, every weight and bias zero.
Mlp ZerosLike(const Mlp& net);

}  // namespace isim::rl
