#include "mlp.hpp"

namespace isim::rl {

namespace {

// tanh of every entry through Eigen's vectorised exp (Eigen vectorises tanh for float only, and
// std::tanh per entry would be most of the update's time): tanh(x) = 1 - 2 / (exp(2x) + 1), x
// clamped to [-20, 20] (tanh(20) rounds to 1), within 3e-16 of std::tanh absolutely.
void TanhInPlace(Eigen::MatrixXd* z) {
  Eigen::ArrayXXd e = (2.0 * z->array().cwiseMax(-20.0).cwiseMin(20.0)).exp();
  z->array() = 1.0 - 2.0 / (e + 1.0);
}

}  // namespace

const Eigen::MatrixXd& Forward(const Mlp& net, const Eigen::MatrixXd& X, MlpActivations* acts) {
  const std::size_t L = net.layers.size();
  acts->a.resize(L + 1);
  acts->a[0] = X;
  for (std::size_t l = 0; l < L; ++l) {
    const MlpLayer& layer = net.layers[l];
    Eigen::MatrixXd& z = acts->a[l + 1];
    z.noalias() = layer.weight * acts->a[l];
    z.colwise() += layer.bias;
    if (l + 1 < L) TanhInPlace(&z);
  }
  return acts->a[L];
}

void Backward(const Mlp& net, const MlpActivations& acts, const Eigen::MatrixXd& d_out, Mlp* grad) {
  Eigen::MatrixXd d = d_out;  // gradient with respect to layer l's pre-activation
  for (std::size_t l = net.layers.size(); l-- > 0;) {
    grad->layers[l].weight.noalias() += d * acts.a[l].transpose();
    grad->layers[l].bias += d.rowwise().sum();
    if (l == 0) break;
    Eigen::MatrixXd up = net.layers[l].weight.transpose() * d;  // d/d a[l]
    // a[l] = tanh(z): d/dz = d/da * (1 - a^2)
    d = (up.array() * (1.0 - acts.a[l].array().square())).matrix();
  }
}

Mlp ZerosLike(const Mlp& net) {
  Mlp z = net;
  for (auto& layer : z.layers) {
    layer.weight.setZero();
    layer.bias.setZero();
  }
  return z;
}

}  // namespace isim::rl
