// The case study: config validation, the training pipeline's reproducibility, and the shipped
// network's acceptance figures (verification on the paper's plane, simplified simulation).
#include <cmath>
#include <iostream>

#include <gtest/gtest.h>

#include "isim/base/json_archive.hpp"
#include "isim/policy/method/paper_ibvs.hpp"
#include "isim/base/errors.hpp"

namespace isim::policy::method {
namespace {

const std::string kShipped = std::string(ISIM_POLICY_DIR) + "/networks/paper_ibvs.json";

void ExpectRejected(const PaperIbvsConfig& cfg, const std::string& key) {
  try {
    Validate(cfg);
    ADD_FAILURE() << "accepted a config with a bad " << key;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'" + key + "'"), std::string::npos) << e.what();
  }
}

TEST(PaperIbvsConfig, DefaultsAreThePapersAndValid) {
  const PaperIbvsConfig cfg;
  EXPECT_NO_THROW(Validate(cfg));
  EXPECT_EQ(cfg.problem.eta, 2.0);
  EXPECT_EQ(cfg.problem.roi.c_z_m, (std::vector<double>{0.5, 50}));
  EXPECT_EQ(cfg.problem.roi.v_z_mps, (std::vector<double>{0.1, 15}));
  EXPECT_EQ(cfg.problem.roi.omega_y_radps, (std::vector<double>{-0.2, 0.2}));
  EXPECT_EQ(cfg.training.hidden_layers, (std::vector<int>{16, 16, 16}));
  EXPECT_EQ(cfg.particle.initial_states.size(), 6u);
  EXPECT_GE(static_cast<long long>(cfg.verify.reference_resolution[0]) * cfg.verify.reference_resolution[1],
            1000000LL);
}

TEST(PaperIbvsConfig, ValidateNamesTheOffendingKey) {
  PaperIbvsConfig c;
  c.problem.roi.c_z_m = {50, 0.5};
  ExpectRejected(c, "problem.roi.c_z_m");
  c = PaperIbvsConfig{};
  c.problem.roi.pbar = {0.3, 0.3};
  ExpectRejected(c, "problem.roi.pbar");
  c = PaperIbvsConfig{};
  c.problem.roi.c_z_m = {0, 50};  // D has 1/c_z
  ExpectRejected(c, "problem.roi.c_z_m");
  c = PaperIbvsConfig{};
  c.problem.eta = 0;
  ExpectRejected(c, "problem.eta");
  c = PaperIbvsConfig{};
  c.problem.eta = -1;
  ExpectRejected(c, "problem.eta");
  c = PaperIbvsConfig{};
  c.problem.w_gain = 0;
  ExpectRejected(c, "problem.w_gain");
  c = PaperIbvsConfig{};
  c.problem.input_bounds.v_y_mps = {1};
  ExpectRejected(c, "problem.input_bounds.v_y_mps");
  c = PaperIbvsConfig{};
  c.dataset.sampling = "grid";
  c.dataset.grid = {3, 3};
  ExpectRejected(c, "dataset.grid");
  c = PaperIbvsConfig{};
  c.verify.maps[0].v_z_mps = 20;
  ExpectRejected(c, "verify.maps[0].v_z_mps");
  c = PaperIbvsConfig{};
  c.particle.initial_states[2].c_z_m = 0.2;
  ExpectRejected(c, "particle.initial_states[2].c_z_m");
}

TEST(PaperIbvsConfig, JsonArchiveRoundTripsAndRejectsUnknownKeys) {
  PaperIbvsConfig c;
  c.seed = 17;
  c.dataset.log_spaced = {"c_z_m"};
  c.particle.initial_states.push_back({12, 0.1, 0.2});
  const nlohmann::json j = ToJson(c);
  const PaperIbvsConfig r = FromJson<PaperIbvsConfig>(j, "mem");
  EXPECT_EQ(ToJson(r), j);
  nlohmann::json bad = j;
  bad["problem"]["roi"]["speed"] = {1, 2};
  try {
    FromJson<PaperIbvsConfig>(bad, "mem");
    ADD_FAILURE() << "unknown key accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("problem.roi.speed"), std::string::npos) << e.what();
  }
  bad = j;
  bad["training"]["loss"] = "huber";
  EXPECT_THROW(FromJson<PaperIbvsConfig>(bad, "mem"), InputError);
}

// ---- The shipped network (policy/networks/paper_ibvs.json) ----

TEST(ShippedPolicy, ViolationFractionAtThePapersPlaneIsBelowTwoPercentPerAxis) {
  const PolicyFile f = LoadPolicyFile(kShipped);
  const PaperIbvsConfig cfg = ConfigFromPolicy(f);
  for (Axis axis : {Axis::kX, Axis::kY}) {
    const Problem p = MakePaperIbvsProblem(cfg.problem, axis);
    const StateGrid g = PaperSliceGrid(cfg.problem, axis, PaperIbvsSlice{15, 0, 0}, 1000, 1000, "ref");
    const VerifyResult r = VerifyGrid(p, NetworkBatchPolicy(f.Network(AxisName(axis))), g, 2);
    EXPECT_EQ(r.samples, 1000000);
    EXPECT_LE(r.violation_fraction, 0.02) << AxisName(axis);
    // Where the violations are: near pbar = 0 (the paper's figure), not out in the RoI.
    ASSERT_GT(r.violations, 0) << "a regression fit is never exact; zero would be suspicious";
    EXPECT_LE(std::max(std::abs(r.violation_bbox_lo(0)), std::abs(r.violation_bbox_hi(0))), 0.25)
        << AxisName(axis);
    EXPECT_LE(std::abs(r.largest.centroid(0)), 0.05) << AxisName(axis);
    std::cout << "[ shipped ] " << AxisName(axis) << ": violation fraction " << r.violation_fraction
              << ", largest region " << r.largest.cells << " cells, pbar in [" << r.largest.bbox_lo(0)
              << ", " << r.largest.bbox_hi(0) << "], c_z in [" << r.largest.bbox_lo(2) << ", "
              << r.largest.bbox_hi(2) << "]\n";
  }
}

// Found by fuzzing (tests/fuzz/): a "problem" section of another JSON type, or a non-string
// name, is refused with InputError (json::value() threw type_error).
TEST(ShippedPolicy, ConfigFromPolicyRefusesAProblemOfAnotherType) {
  PolicyFile f = LoadPolicyFile(kShipped);
  EXPECT_NO_THROW(ConfigFromPolicy(f));
  for (const nlohmann::json& problem : {nlohmann::json::array({1}), nlohmann::json(7), nlohmann::json(nullptr),
                                        nlohmann::json{{"name", 7}}, nlohmann::json::object()}) {
    f.problem = problem;
    EXPECT_THROW(ConfigFromPolicy(f), InputError) << problem.dump();
  }
}

TEST(ShippedPolicy, ParticleSimulationConvergesWithTrueAndFixedDistance) {
  const PolicyFile f = LoadPolicyFile(kShipped);
  const PaperIbvsConfig cfg = ConfigFromPolicy(f);
  IbvsNetworkPolicy pol(f);
  const LateralCommand cmd = [&](double px, double py, double vz, double cz) {
    return pol.Command(px, py, vz, cz);
  };
  double worst[2] = {0, 0};
  for (int mode = 0; mode < 2; ++mode)
    for (std::size_t i = 0; i < cfg.particle.initial_states.size(); ++i) {
      const ParticleRun r = SimulateParticle(cfg.particle, cfg.particle.initial_states[i], cmd, mode == 1);
      ASSERT_EQ(r.status, "ok");
      const double p = std::hypot(r.final_abs_px, r.final_abs_py);
      EXPECT_LT(p, 0.1) << (mode ? "fixed" : "true") << " c_z, state " << i + 1;
      worst[mode] = std::max(worst[mode], p);
    }
  std::cout << "[ shipped ] max final |pbar| at c_z = 0.5 m: true c_z " << worst[0] << ", fixed c_z "
            << worst[1] << "\n";
  EXPECT_LE(worst[1], worst[0]) << "the paper: the fixed 10 m distance converges better";
}

}  // namespace
}  // namespace isim::policy::method
