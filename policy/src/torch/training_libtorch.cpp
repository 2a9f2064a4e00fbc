// LibTorch training of the policy networks (part of the isim_torch module; the method library
// reaches it through isim/policy/torch_module.hpp).
#include "libtorch_parts.hpp"

#include <algorithm>
#include <cmath>
#include <mutex>
#include <numeric>
#include <random>

#include <torch/torch.h>

#include "isim/base/random.hpp"
#include "isim/base/errors.hpp"

namespace isim::policy::method {

namespace {

// tanh MLP with a linear output layer, in double precision. All weights and biases live in one
// flat leaf tensor `theta` (split into per-layer views each forward pass), so Adam updates one
// tensor per step instead of two per layer: a small network's step is dominated by per-op
// overhead, and this halves the op count.
struct FlatMlp {
  explicit FlatMlp(const std::vector<int>& s) : sizes(s) {
    for (std::size_t l = 0; l + 1 < sizes.size(); ++l) {
      chunks.push_back(static_cast<std::int64_t>(sizes[l + 1]) * sizes[l]);  // weight, out x in
      chunks.push_back(sizes[l + 1]);                                        // bias
    }
    std::int64_t n = 0;
    for (auto c : chunks) n += c;
    theta = torch::zeros({n}, torch::TensorOptions().dtype(torch::kFloat64)).set_requires_grad(true);
  }
  std::size_t layers() const { return sizes.size() - 1; }
  torch::Tensor forward(torch::Tensor z) const {
    const std::vector<torch::Tensor> parts = torch::split_with_sizes(theta, chunks);
    for (std::size_t l = 0; l < layers(); ++l) {
      const torch::Tensor w = parts[2 * l].view({sizes[l + 1], sizes[l]});
      z = torch::addmm(parts[2 * l + 1], z, w.t());
      if (l + 1 < layers()) z = torch::tanh(z);
    }
    return z;
  }
  // Offset of layer l's weight (bias follows it) in theta.
  std::int64_t Offset(std::size_t l) const {
    std::int64_t o = 0;
    for (std::size_t i = 0; i < 2 * l; ++i) o += chunks[i];
    return o;
  }
  void Set(std::size_t l, const Eigen::MatrixXd& w, const Eigen::VectorXd& b) {
    torch::NoGradGuard ng;
    auto a = theta.accessor<double, 1>();
    std::int64_t o = Offset(l);
    for (Eigen::Index r = 0; r < w.rows(); ++r)
      for (Eigen::Index c = 0; c < w.cols(); ++c) a[o++] = w(r, c);
    for (Eigen::Index r = 0; r < b.size(); ++r) a[o++] = b(r);
  }
  MlpLayer Get(std::size_t l) const {
    const torch::Tensor t = theta.detach().contiguous();
    auto a = t.accessor<double, 1>();
    MlpLayer L;
    L.weight.resize(sizes[l + 1], sizes[l]);
    L.bias.resize(sizes[l + 1]);
    std::int64_t o = Offset(l);
    for (Eigen::Index r = 0; r < L.weight.rows(); ++r)
      for (Eigen::Index c = 0; c < L.weight.cols(); ++c) L.weight(r, c) = a[o++];
    for (Eigen::Index r = 0; r < L.bias.size(); ++r) L.bias(r) = a[o++];
    return L;
  }

  std::vector<int> sizes;
  std::vector<std::int64_t> chunks;
  torch::Tensor theta;
};

void SingleThreaded() {
  static std::once_flag once;
  std::call_once(once, [] { at::set_num_threads(1); });
}

// Eigen k x N (column per sample) -> torch N x k.
torch::Tensor ToTensor(const Eigen::MatrixXd& m) {
  Eigen::MatrixXd copy = m;  // from_blob needs a mutable pointer; clone() below owns the data
  return torch::from_blob(copy.data(), {m.cols(), m.rows()}, torch::kFloat64).clone();
}

Eigen::MatrixXd FromTensor(const torch::Tensor& t) {  // N x m -> m x N
  torch::Tensor c = t.contiguous();
  Eigen::MatrixXd out(c.size(1), c.size(0));
  std::copy(c.data_ptr<double>(), c.data_ptr<double>() + c.numel(), out.data());
  return out;
}

std::unique_ptr<FlatMlp> NetFromSpec(const MlpSpec& spec) {
  std::vector<int> sizes = {spec.input_dim()};
  for (const auto& L : spec.layers) sizes.push_back(static_cast<int>(L.bias.size()));
  auto net = std::make_unique<FlatMlp>(sizes);
  for (std::size_t l = 0; l < spec.layers.size(); ++l) net->Set(l, spec.layers[l].weight, spec.layers[l].bias);
  return net;
}

torch::Tensor Loss(const torch::Tensor& pred, const torch::Tensor& target, bool mean_norm) {
  const torch::Tensor e = pred - target;
  if (mean_norm) return (e.pow(2).sum(1) + 1e-20).sqrt().mean();  // eps keeps d/de finite at 0
  return e.pow(2).mean();
}

// Fisher-Yates with our generator (std::shuffle's algorithm is implementation-defined).
void Shuffle(std::vector<std::int64_t>* v, std::mt19937_64* rng) {
  for (std::size_t i = v->size(); i > 1; --i) {
    const std::size_t j = static_cast<std::size_t>((*rng)() % i);
    std::swap((*v)[i - 1], (*v)[j]);
  }
}

}  // namespace

TrainResult LibTorchTrainNetwork(const Eigen::MatrixXd& inputs, const Eigen::MatrixXd& targets,
                                 const Eigen::VectorXd& in_lo, const Eigen::VectorXd& in_hi,
                                 const TrainingConfig& cfg, std::uint64_t seed, const EpochFn& progress) {
  SingleThreaded();
  const Eigen::Index k = inputs.rows(), m = targets.rows(), N = inputs.cols();
  if (N < 2) throw InputError("training: need at least 2 data points, got " + std::to_string(N));
  if (targets.cols() != N || in_lo.size() != k || in_hi.size() != k)
    throw InputError("training: inputs, targets and input box sizes differ");
  if (cfg.hidden_layers.empty()) throw InputError("key 'training.hidden_layers': needs at least one layer");
  if (cfg.learning_rate_final > cfg.learning_rate)
    throw InputError("key 'training.learning_rate_final': must not exceed learning_rate");
  torch::manual_seed(seed);  // nothing below draws from torch's generator; set for safety

  // Normalisation: the input box to [-1, 1], targets to zero mean and unit deviation.
  TrainResult res;
  MlpSpec& spec = res.net;
  spec.activation = cfg.activation;
  for (Eigen::Index i = 0; i < k; ++i) spec.input_names.push_back("in" + std::to_string(i));
  for (Eigen::Index i = 0; i < m; ++i) spec.output_names.push_back("out" + std::to_string(i));
  spec.input_offset = 0.5 * (in_lo + in_hi);
  spec.input_scale = 0.5 * (in_hi - in_lo);
  if (!(spec.input_scale.array() > 0).all()) throw InputError("training: empty input box");
  spec.output_offset = targets.rowwise().mean();
  spec.output_scale.resize(m);
  for (Eigen::Index i = 0; i < m; ++i) {
    const double sd = std::sqrt((targets.row(i).array() - spec.output_offset(i)).square().mean());
    spec.output_scale(i) = sd > 0 ? sd : 1.0;
  }
  const Eigen::MatrixXd xn =
      (inputs.colwise() - spec.input_offset).array().colwise() / spec.input_scale.array();
  const Eigen::MatrixXd yn =
      (targets.colwise() - spec.output_offset).array().colwise() / spec.output_scale.array();

  // Seeded split into training and validation points.
  std::vector<std::int64_t> order(static_cast<std::size_t>(N));
  std::iota(order.begin(), order.end(), 0);
  std::mt19937_64 split_rng(DeriveSeed(seed, 11));
  Shuffle(&order, &split_rng);
  const std::int64_t n_val = std::min<std::int64_t>(
      N - 1, static_cast<std::int64_t>(std::floor(cfg.validation_fraction * static_cast<double>(N))));
  std::vector<std::int64_t> val_idx(order.begin(), order.begin() + n_val);
  std::vector<std::int64_t> tr_idx(order.begin() + n_val, order.end());
  std::sort(val_idx.begin(), val_idx.end());
  std::sort(tr_idx.begin(), tr_idx.end());
  const torch::Tensor X = ToTensor(xn), Y = ToTensor(yn);
  auto idx_tensor = [](const std::vector<std::int64_t>& v) {
    return torch::tensor(v, torch::TensorOptions().dtype(torch::kInt64));
  };
  const torch::Tensor Xtr = X.index_select(0, idx_tensor(tr_idx)), Ytr = Y.index_select(0, idx_tensor(tr_idx));
  torch::Tensor Xval, Yval;
  if (n_val > 0) {
    Xval = X.index_select(0, idx_tensor(val_idx));
    Yval = Y.index_select(0, idx_tensor(val_idx));
  }
  res.train_points = static_cast<long long>(tr_idx.size());
  res.validation_points = n_val;

  // Glorot-uniform weights, zero biases, from our generator.
  std::vector<int> sizes = {static_cast<int>(k)};
  for (int h : cfg.hidden_layers) sizes.push_back(h);
  sizes.push_back(static_cast<int>(m));
  FlatMlp net(sizes);
  std::mt19937_64 init_rng(DeriveSeed(seed, 12));
  for (std::size_t l = 0; l + 1 < sizes.size(); ++l) {
    const double a = std::sqrt(6.0 / (sizes[l] + sizes[l + 1]));
    Eigen::MatrixXd w(sizes[l + 1], sizes[l]);
    for (Eigen::Index r = 0; r < w.rows(); ++r)
      for (Eigen::Index c = 0; c < w.cols(); ++c) w(r, c) = a * (2.0 * Uniform01(&init_rng) - 1.0);
    net.Set(l, w, Eigen::VectorXd::Zero(sizes[l + 1]));
  }

  const bool mean_norm = cfg.loss == "mean_norm";
  torch::optim::Adam opt(std::vector<torch::Tensor>{net.theta}, torch::optim::AdamOptions(cfg.learning_rate));
  std::mt19937_64 batch_rng(DeriveSeed(seed, 13));
  std::vector<std::int64_t> perm(tr_idx.size());
  std::iota(perm.begin(), perm.end(), 0);
  const std::int64_t n_tr = static_cast<std::int64_t>(perm.size());
  for (int e = 0; e < cfg.epochs; ++e) {
    const double frac = cfg.epochs > 1 ? static_cast<double>(e) / (cfg.epochs - 1) : 0.0;
    const double lr = cfg.learning_rate * std::pow(cfg.learning_rate_final / cfg.learning_rate, frac);
    for (auto& group : opt.param_groups())
      static_cast<torch::optim::AdamOptions&>(group.options()).lr(lr);
    Shuffle(&perm, &batch_rng);
    const torch::Tensor p = idx_tensor(perm);
    const torch::Tensor Xs = Xtr.index_select(0, p), Ys = Ytr.index_select(0, p);
    double sum = 0;
    for (std::int64_t b = 0; b < n_tr; b += cfg.batch_size) {
      const std::int64_t len = std::min<std::int64_t>(cfg.batch_size, n_tr - b);
      opt.zero_grad();
      torch::Tensor loss = Loss(net.forward(Xs.narrow(0, b, len)), Ys.narrow(0, b, len), mean_norm);
      loss.backward();
      opt.step();
      sum += loss.item<double>() * static_cast<double>(len);
    }
    res.train_loss.push_back(sum / static_cast<double>(n_tr));
    double val = std::nan("");
    if (n_val > 0) {
      torch::NoGradGuard ng;
      val = Loss(net.forward(Xval), Yval, mean_norm).item<double>();
    }
    res.validation_loss.push_back(val);
    if (!std::isfinite(res.train_loss.back()))
      throw std::runtime_error("training diverged (non-finite loss) at epoch " + std::to_string(e + 1));
    if (progress) progress(e + 1, cfg.epochs, res.train_loss.back(), val);
  }

  // Export the trained weights.
  for (std::size_t l = 0; l < net.layers(); ++l) spec.layers.push_back(net.Get(l));
  return res;
}

Eigen::MatrixXd LibTorchForward(const MlpSpec& spec, const Eigen::MatrixXd& inputs) {
  SingleThreaded();
  ValidateMlpSpec(spec, "TorchForward");
  auto net = NetFromSpec(spec);
  torch::NoGradGuard ng;
  auto row = [](const Eigen::VectorXd& v) {
    return torch::from_blob(const_cast<double*>(v.data()), {1, v.size()}, torch::kFloat64).clone();
  };
  const torch::Tensor X = ToTensor(inputs);
  const torch::Tensor Z = (X - row(spec.input_offset)) / row(spec.input_scale);
  const torch::Tensor Y = net->forward(Z) * row(spec.output_scale) + row(spec.output_offset);
  return FromTensor(Y);
}

}  // namespace isim::policy::method
