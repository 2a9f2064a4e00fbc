// LibTorch training: learns, is reproducible, and the Eigen evaluator matches LibTorch.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <random>

#include <gtest/gtest.h>

#include "isim/policy/method/paper_ibvs.hpp"
#include "isim/policy/method/training.hpp"
#include "isim/base/atomic_file.hpp"
#include "isim/base/random.hpp"
#include "isim/base/errors.hpp"

namespace isim::policy::method {
namespace {

// Inputs in [-2, 2]^2, target y = sin(x1) + 0.5 x2^2 (a smooth function a 2x16 net can fit).
void SmoothData(int n, std::uint64_t seed, Eigen::MatrixXd* x, Eigen::MatrixXd* y) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-2, 2);
  x->resize(2, n);
  y->resize(1, n);
  for (int j = 0; j < n; ++j) {
    (*x)(0, j) = u(rng);
    (*x)(1, j) = u(rng);
    (*y)(0, j) = std::sin((*x)(0, j)) + 0.5 * (*x)(1, j) * (*x)(1, j);
  }
}

TrainingConfig SmallConfig() {
  TrainingConfig c;
  c.hidden_layers = {16, 16};
  c.epochs = 30;
  c.batch_size = 64;
  c.learning_rate = 1e-2;
  c.learning_rate_final = 1e-3;
  return c;
}

TEST(TrainNetwork, LearnsASmoothFunction) {
  Eigen::MatrixXd x, y;
  SmoothData(3000, 1, &x, &y);
  const TrainResult r = TrainNetwork(x, y, Eigen::Vector2d(-2, -2), Eigen::Vector2d(2, 2),
                                     SmallConfig(), 7);
  ASSERT_EQ(r.train_loss.size(), 30u);
  EXPECT_LT(r.train_loss.back(), 0.2 * r.train_loss.front());
  // Independent check on fresh points, physical units.
  Eigen::MatrixXd xt, yt;
  SmoothData(1000, 2, &xt, &yt);
  const Eigen::MatrixXd pred = MlpEvaluator(r.net).EvalBatch(xt);
  const double mae = (pred - yt).array().abs().mean();
  EXPECT_LT(mae, 0.05) << "target range is about [-1, 3]";
}

TEST(TrainNetwork, MseLossIsSelectableAndDecreases) {
  Eigen::MatrixXd x, y;
  SmoothData(1000, 3, &x, &y);
  TrainingConfig c = SmallConfig();
  c.loss = "mse";
  c.epochs = 30;
  const TrainResult r = TrainNetwork(x, y, Eigen::Vector2d(-2, -2), Eigen::Vector2d(2, 2), c, 1);
  EXPECT_LT(r.train_loss.back(), 0.1 * r.train_loss.front());
  EXPECT_LT(r.validation_loss.back(), 0.1 * r.train_loss.front());
}

TEST(TrainNetwork, SameSeedIdenticalWeightsOtherSeedDiffers) {
  Eigen::MatrixXd x, y;
  SmoothData(800, 4, &x, &y);
  TrainingConfig c = SmallConfig();
  c.epochs = 4;
  auto run = [&](std::uint64_t seed) {
    return MlpSpecToJson(TrainNetwork(x, y, Eigen::Vector2d(-2, -2), Eigen::Vector2d(2, 2), c, seed).net)
        .dump();
  };
  const std::string a = run(11), b = run(11), d = run(12);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, d);
}

TEST(TrainNetwork, RejectsUnusableData) {
  TrainingConfig c = SmallConfig();
  EXPECT_THROW(TrainNetwork(Eigen::MatrixXd(2, 1), Eigen::MatrixXd(1, 1), Eigen::Vector2d(-1, -1),
                            Eigen::Vector2d(1, 1), c, 1),
               InputError);
  EXPECT_THROW(TrainNetwork(Eigen::MatrixXd::Zero(2, 10), Eigen::MatrixXd::Zero(1, 9),
                            Eigen::Vector2d(-1, -1), Eigen::Vector2d(1, 1), c, 1),
               InputError);
}

// Eigen (isim_nn, from the file on disk) against LibTorch's forward pass of the trained weights.
double MaxEigenTorchDifference(const MlpSpec& trained, const std::string& path,
                               const Eigen::VectorXd& lo, const Eigen::VectorXd& hi) {
  PolicyFile f;
  f.source = path;
  f.networks["x"] = trained;
  f.networks["x"].name = "x";
  WriteFileAtomic(path, DumpPolicyJson(PolicyFileToJson(f)));
  const MlpEvaluator eigen(LoadPolicyFile(path).Network("x"));
  std::mt19937_64 rng(99);
  Eigen::MatrixXd in(lo.size(), 10000);
  for (Eigen::Index j = 0; j < in.cols(); ++j)
    for (Eigen::Index i = 0; i < lo.size(); ++i) {
      // 10 % of the points outside the box (extrapolation, saturated units).
      const double t = Uniform01(&rng) * 1.2 - 0.1;
      in(i, j) = lo(i) + t * (hi(i) - lo(i));
    }
  const Eigen::MatrixXd a = eigen.EvalBatch(in);
  const Eigen::MatrixXd b = TorchForward(trained, in);
  return (a - b).cwiseAbs().maxCoeff();
}

TEST(EigenEvaluator, MatchesLibTorchOn1e4InputsForAFreshlyTrainedNetwork) {
  const PaperIbvsProblemConfig pc;
  const Problem p = MakePaperIbvsProblem(pc, Axis::kX);
  DatasetConfig dc;
  dc.samples = 3000;
  const Dataset d = SearchDataset(p, dc, 1);
  TrainingConfig c;  // the paper's 3 x 16 tanh
  c.epochs = 3;
  const Eigen::MatrixXd in = d.x.topRows(3);
  TrainResult r = TrainNetwork(in, d.u, p.roi_lo.head(3), p.roi_hi.head(3), c, 5);
  r.net.input_names = {"pbar_x", "v_z_mps", "c_z_m"};
  r.net.output_names = {"v_x_mps"};
  const std::string path = (std::filesystem::temp_directory_path() / "isim_eigen_torch_test.json").string();
  const double diff = MaxEigenTorchDifference(r.net, path, p.roi_lo.head(3), p.roi_hi.head(3));
  std::remove(path.c_str());
  std::cout << "[ eigen-vs-torch ] fresh network: max |difference| " << diff << " m/s\n";
  EXPECT_LT(diff, 1e-6) << "outputs are in m/s, up to ~135";
}

TEST(EigenEvaluator, MatchesLibTorchOn1e4InputsForTheShippedNetworks) {
  const PolicyFile f = LoadPolicyFile(std::string(ISIM_POLICY_DIR) + "/networks/paper_ibvs.json");
  const PaperIbvsConfig cfg = ConfigFromPolicy(f);
  for (Axis axis : {Axis::kX, Axis::kY}) {
    const Problem p = MakePaperIbvsProblem(cfg.problem, axis);
    const std::string path = (std::filesystem::temp_directory_path() /
                              (std::string("isim_shipped_") + AxisName(axis) + ".json")).string();
    const double diff =
        MaxEigenTorchDifference(f.Network(AxisName(axis)), path, p.roi_lo.head(3), p.roi_hi.head(3));
    std::remove(path.c_str());
    std::cout << "[ eigen-vs-torch ] shipped " << AxisName(axis) << ": max |difference| " << diff << " m/s\n";
    EXPECT_LT(diff, 1e-6) << AxisName(axis);
  }
}

}  // namespace
}  // namespace isim::policy::method
