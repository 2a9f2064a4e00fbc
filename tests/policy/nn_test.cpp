// isim_nn: the Eigen MLP evaluator and policy files (no LibTorch).
#include <cmath>
#include <fstream>
#include <random>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "isim/policy/method/mlp.hpp"
#include "isim/policy/method/policy_file.hpp"
#include "isim/base/errors.hpp"

namespace isim::policy::method {
namespace {

MlpSpec RandomSpec(const std::vector<int>& sizes, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0.0, 0.8);
  MlpSpec s;
  s.name = "x";
  for (int i = 0; i < sizes.front(); ++i) s.input_names.push_back("in" + std::to_string(i));
  for (int i = 0; i < sizes.back(); ++i) s.output_names.push_back("out" + std::to_string(i));
  for (std::size_t l = 0; l + 1 < sizes.size(); ++l) {
    MlpLayer L;
    L.weight = Eigen::MatrixXd::NullaryExpr(sizes[l + 1], sizes[l], [&] { return n(rng); });
    L.bias = Eigen::VectorXd::NullaryExpr(sizes[l + 1], [&] { return n(rng); });
    s.layers.push_back(L);
  }
  s.input_offset = Eigen::VectorXd::NullaryExpr(sizes.front(), [&] { return n(rng); });
  s.input_scale = Eigen::VectorXd::NullaryExpr(sizes.front(), [&] { return 0.5 + std::abs(n(rng)); });
  s.output_offset = Eigen::VectorXd::NullaryExpr(sizes.back(), [&] { return n(rng); });
  s.output_scale = Eigen::VectorXd::NullaryExpr(sizes.back(), [&] { return 0.5 + std::abs(n(rng)); });
  return s;
}

// Independent forward pass: plain loops and std::tanh.
Eigen::VectorXd NaiveForward(const MlpSpec& s, const Eigen::VectorXd& x) {
  std::vector<double> z(static_cast<std::size_t>(x.size()));
  for (Eigen::Index i = 0; i < x.size(); ++i) z[i] = (x(i) - s.input_offset(i)) / s.input_scale(i);
  for (std::size_t l = 0; l < s.layers.size(); ++l) {
    const auto& L = s.layers[l];
    std::vector<double> next(static_cast<std::size_t>(L.weight.rows()));
    for (Eigen::Index r = 0; r < L.weight.rows(); ++r) {
      double acc = L.bias(r);
      for (Eigen::Index c = 0; c < L.weight.cols(); ++c) acc += L.weight(r, c) * z[c];
      next[r] = l + 1 < s.layers.size() ? std::tanh(acc) : acc;
    }
    z = next;
  }
  Eigen::VectorXd y(static_cast<Eigen::Index>(z.size()));
  for (std::size_t i = 0; i < z.size(); ++i) y(i) = s.output_offset(i) + s.output_scale(i) * z[i];
  return y;
}

TEST(MlpEvaluator, MatchesIndependentForwardPassOn1e4Inputs) {
  const MlpSpec s = RandomSpec({3, 16, 16, 16, 1}, 1);
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> u(-30, 30);  // includes saturated tanh units
  Eigen::MatrixXd X(3, 10000);
  for (Eigen::Index j = 0; j < X.cols(); ++j)
    for (int i = 0; i < 3; ++i) X(i, j) = u(rng);
  MlpEvaluator ev(s);
  const Eigen::MatrixXd Y = ev.EvalBatch(X);
  double worst = 0;
  for (Eigen::Index j = 0; j < X.cols(); ++j) {
    const Eigen::VectorXd ref = NaiveForward(s, X.col(j));
    worst = std::max(worst, std::abs(Y(0, j) - ref(0)));
    ASSERT_NEAR(ev.Eval(X.col(j))(0), Y(0, j), 1e-13) << "single and batch evaluation differ at " << j;
    // The fixed-size path of the paper's shape against the same independent pass.
    const Eigen::Vector3d xj = X.col(j);
    ASSERT_NEAR(ev.Eval1(xj.data()), ref(0), 1e-12) << "fixed-size evaluation differs at " << j;
  }
  EXPECT_LT(worst, 1e-12);
}

// Other shapes take the general path through Eval1 and agree with the independent pass too.
TEST(MlpEvaluator, SingleOutputOfOtherShapes) {
  for (const std::vector<int>& sizes : {std::vector<int>{3, 8, 1}, {3, 16, 16, 1}, {2, 16, 16, 16, 1}}) {
    const MlpSpec s = RandomSpec(sizes, 5);
    MlpEvaluator ev(s);
    std::mt19937_64 rng(9);
    std::uniform_real_distribution<double> u(-3, 3);
    for (int k = 0; k < 100; ++k) {
      Eigen::VectorXd x(sizes.front());
      for (Eigen::Index i = 0; i < x.size(); ++i) x(i) = u(rng);
      EXPECT_NEAR(ev.Eval1(x.data()), NaiveForward(s, x)(0), 1e-12);
    }
  }
}

TEST(MlpEvaluator, MultiOutputShapes) {
  const MlpSpec s = RandomSpec({4, 5, 2}, 3);
  MlpEvaluator ev(s);
  const Eigen::MatrixXd X = Eigen::MatrixXd::Random(4, 7);
  const Eigen::MatrixXd Y = ev.EvalBatch(X);
  ASSERT_EQ(Y.rows(), 2);
  ASSERT_EQ(Y.cols(), 7);
  for (int j = 0; j < 7; ++j) EXPECT_NEAR((Y.col(j) - NaiveForward(s, X.col(j))).norm(), 0, 1e-13);
}

TEST(MlpSpecJson, RoundTripIsBitExact) {
  const MlpSpec s = RandomSpec({3, 16, 16, 16, 1}, 4);
  const std::string text = MlpSpecToJson(s).dump();
  const MlpSpec r = MlpSpecFromJson(nlohmann::json::parse(text), "test");
  ASSERT_EQ(r.layers.size(), s.layers.size());
  for (std::size_t l = 0; l < s.layers.size(); ++l) {
    EXPECT_TRUE((r.layers[l].weight.array() == s.layers[l].weight.array()).all());
    EXPECT_TRUE((r.layers[l].bias.array() == s.layers[l].bias.array()).all());
  }
  EXPECT_TRUE((r.input_scale.array() == s.input_scale.array()).all());
  EXPECT_TRUE((r.output_offset.array() == s.output_offset.array()).all());
  EXPECT_EQ(r.hidden_sizes(), (std::vector<int>{16, 16, 16}));
}

TEST(MlpSpecJson, RejectsMalformedNetworks) {
  const MlpSpec s = RandomSpec({3, 4, 1}, 5);
  const nlohmann::json good = MlpSpecToJson(s);
  auto expect_bad = [&](nlohmann::json j, const std::string& needle) {
    try {
      MlpSpecFromJson(j, "file.json");
      ADD_FAILURE() << "accepted a network with " << needle;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("file.json"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  nlohmann::json j = good;
  j["layers"][0]["weight"][0].push_back(1.0);
  expect_bad(j, "rows differ");
  j = good;
  j["layers"][1]["weight"][0].push_back(1.0);
  expect_bad(j, "columns");
  j = good;
  j["input_scale"][0] = -1.0;
  expect_bad(j, "positive scales");
  j = good;
  j.erase("layers");
  expect_bad(j, "missing 'layers'");
  j = good;
  j["activation"] = "relu";
  expect_bad(j, "unsupported activation");
  j = good;
  j["input_names"] = {"a"};
  expect_bad(j, "input_names");
  j = good;
  j["layers"][0]["bias"] = {1.0};
  expect_bad(j, "bias size");
}

PolicyFile TwoLinearNetworks() {
  // Linear networks (no hidden layer): v = a.(pbar, v_z, c_z) + b exactly.
  PolicyFile f;
  f.source = "mem";
  for (const std::string ax : {"x", "y"}) {
    MlpSpec s;
    s.name = ax;
    s.input_names = {"pbar_" + ax, "v_z_mps", "c_z_m"};
    s.output_names = {"v_" + ax + "_mps"};
    MlpLayer L;
    L.weight = Eigen::RowVector3d(ax == "x" ? 2.0 : -1.0, 0.5, 0.25);
    L.bias = Eigen::VectorXd::Constant(1, ax == "x" ? 1.0 : 0.0);
    s.layers = {L};
    s.input_offset = Eigen::Vector3d::Zero();
    s.input_scale = Eigen::Vector3d::Ones();
    s.output_offset = Eigen::VectorXd::Zero(1);
    s.output_scale = Eigen::VectorXd::Ones(1);
    f.networks[ax] = s;
  }
  return f;
}

TEST(PolicyFile, IbvsPolicyRoutesInputsByName) {
  const PolicyFile f = ParsePolicyFile(PolicyFileToJson(TwoLinearNetworks()), "mem");
  IbvsNetworkPolicy pol(f);
  const Eigen::Vector2d v = pol.Command(0.2, -0.4, 15, 8);
  EXPECT_DOUBLE_EQ(v(0), 2.0 * 0.2 + 0.5 * 15 + 0.25 * 8 + 1.0);
  EXPECT_DOUBLE_EQ(v(1), -1.0 * -0.4 + 0.5 * 15 + 0.25 * 8);
}

TEST(PolicyFile, RejectsForeignDocuments) {
  nlohmann::json doc = PolicyFileToJson(TwoLinearNetworks());
  doc["format"] = "something else";
  EXPECT_THROW(ParsePolicyFile(doc, "f"), InputError);
  doc = PolicyFileToJson(TwoLinearNetworks());
  doc["version"] = 99;
  EXPECT_THROW(ParsePolicyFile(doc, "f"), InputError);
  doc = PolicyFileToJson(TwoLinearNetworks());
  doc["networks"]["x"]["name"] = "y";
  EXPECT_THROW(ParsePolicyFile(doc, "f"), InputError);
  EXPECT_THROW(LoadPolicyFile("/nonexistent/policy.json"), InputError);
  PolicyFile wrong = TwoLinearNetworks();
  wrong.networks["x"].input_names = {"c_z_m", "v_z_mps", "pbar_x"};
  EXPECT_THROW(IbvsNetworkPolicy{wrong}, InputError);
}

// Found by fuzzing (tests/fuzz/): defects of the document's types end in InputError, and a
// version that only wraps round to 1 as an int is not version 1.
TEST(PolicyFile, RejectsWrongTypesAndWrappedVersions) {
  nlohmann::json doc = PolicyFileToJson(TwoLinearNetworks());
  doc["format"] = 1;
  EXPECT_THROW(ParsePolicyFile(doc, "f"), InputError);
  doc = PolicyFileToJson(TwoLinearNetworks());
  doc["version"] = 4294967297ULL;  // 2^32 + 1
  EXPECT_THROW(ParsePolicyFile(doc, "f"), InputError);
  doc["version"] = -4294967295LL;  // -(2^32 - 1)
  EXPECT_THROW(ParsePolicyFile(doc, "f"), InputError);
  doc["version"] = 1;
  EXPECT_NO_THROW(ParsePolicyFile(doc, "f"));
  EXPECT_THROW(ParsePolicyJson(R"({"format": "interceptsim.mlp_policy", "version": 1e400})", "f"), InputError);
  EXPECT_THROW(ParsePolicyJson("{\"format\": ", "f"), InputError);
  EXPECT_NO_THROW(ParsePolicyJson(PolicyFileToJson(TwoLinearNetworks()).dump(), "f"));
}

TEST(PolicyFile, ShippedCaseStudyFileHasThePapersArchitecture) {
  const PolicyFile f = LoadPolicyFile(std::string(ISIM_POLICY_DIR) + "/networks/paper_ibvs.json");
  for (const std::string ax : {"x", "y"}) {
    const MlpSpec& s = f.Network(ax);
    EXPECT_EQ(s.hidden_sizes(), (std::vector<int>{16, 16, 16})) << ax;
    EXPECT_EQ(s.activation, "tanh");
    EXPECT_EQ(s.input_names, (std::vector<std::string>{"pbar_" + ax, "v_z_mps", "c_z_m"}));
    EXPECT_EQ(s.output_names, (std::vector<std::string>{"v_" + ax + "_mps"}));
  }
  EXPECT_EQ(f.problem.value("name", ""), "paper_ibvs");
  EXPECT_TRUE(f.training["x"]["loss_curve"].is_array());
  EXPECT_EQ(DumpPolicyJson(PolicyFileToJson(f)).size() > 1000, true);
  IbvsNetworkPolicy pol(f);
  // Sign sanity (independent of training details): the target right of centre calls for a
  // velocity to the right (Eq. derived_Lyapunov: D < 0 needs sign(v) = sign(pbar)).
  EXPECT_GT(pol.Command(0.5, 0.5, 15, 20)(0), 0);
  EXPECT_LT(pol.Command(-0.5, -0.5, 15, 20)(1), 0);
}

}  // namespace
}  // namespace isim::policy::method
