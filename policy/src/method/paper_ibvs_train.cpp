// The case study's training pipeline (TrainPaperIbvs): the one part of paper_ibvs that needs
// LibTorch (through TrainNetwork), kept in its own file so code that only verifies or simulates
// does not pull LibTorch in.
#include <chrono>
#include <mutex>
#include <sstream>
#include <thread>

#include "isim/base/json_archive.hpp"
#include "isim/policy/method/paper_ibvs.hpp"
#include "isim/base/format.hpp"
#include "isim/base/random.hpp"
#include "isim/base/errors.hpp"
#include "isim/base/stopwatch.hpp"

namespace isim::policy::method {

namespace {

nlohmann::json Vec(const Eigen::VectorXd& v) {
  nlohmann::json a = nlohmann::json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(v(i));
  return a;
}

}  // namespace

namespace {

nlohmann::json AxisProblemJson(const Problem& p, Axis axis) {
  nlohmann::json j;
  j["state_names"] = p.state_names;
  j["input_names"] = p.input_names;
  j["policy_inputs"] = p.PolicyInputNames();
  j["roi_lo"] = Vec(p.roi_lo);
  j["roi_hi"] = Vec(p.roi_hi);
  j["input_lo"] = Vec(p.u_lo);
  j["input_hi"] = Vec(p.u_hi);
  j["eta"] = p.eta;
  if (axis == Axis::kX) {
    j["V"] = "0.5*pbar_x^2";
    j["W"] = "w_gain*pbar_x^2";
    j["D"] = "pbar_x*(-v_x_mps/c_z_m + v_z_mps*pbar_x/c_z_m - (1 + pbar_x^2)*omega_y_radps)";
  } else {
    j["V"] = "0.5*pbar_y^2";
    j["W"] = "w_gain*pbar_y^2";
    j["D"] = "pbar_y*(-v_y_mps/c_z_m + v_z_mps*pbar_y/c_z_m - pbar_x*pbar_y*omega_y_radps)";
  }
  return j;
}

nlohmann::json DatasetStats(const Dataset& d, double seconds) {
  (void)seconds;
  return {{"sampled", d.sampled},
          {"kept", d.kept},
          {"kept_inexact", d.kept_inexact},
          {"excluded_infeasible", d.excluded_infeasible},
          {"excluded_inexact", d.excluded_inexact},
          {"excluded_equilibrium", d.excluded_equilibrium},
          {"excluded", d.excluded()},
          {"max_residual", d.residual.size() ? d.residual.maxCoeff() : 0.0},
          {"solver_evaluations", d.evaluations}};
}

}  // namespace

PaperTrainOutput TrainPaperIbvs(const PaperIbvsConfig& cfg, const LogFn& log_in) {
  Validate(cfg);
  std::mutex log_mu;
  auto log = [&](const std::string& s) {
    if (!log_in) return;
    std::lock_guard<std::mutex> lock(log_mu);
    log_in(s);
  };
  const std::uint64_t seed = static_cast<std::uint64_t>(cfg.seed);
  const Axis axes[2] = {Axis::kX, Axis::kY};
  Problem problems[2] = {MakePaperIbvsProblem(cfg.problem, Axis::kX),
                         MakePaperIbvsProblem(cfg.problem, Axis::kY)};
  PaperTrainOutput out;
  Dataset* datasets[2] = {&out.dataset_x, &out.dataset_y};

  // 1. Datasets (Eq. searchingdatacondition), both axes; the solver uses all threads.
  for (int a = 0; a < 2; ++a) {
    const auto t0 = std::chrono::steady_clock::now();
    const std::string ax = AxisName(axes[a]);
    long long next_report = 0;
    *datasets[a] = SearchDataset(
        problems[a], AxisDatasetConfig(cfg.dataset, axes[a]), DeriveSeed(seed, 100 + a), cfg.threads,
        [&](long long done, long long total) {
          if (done >= next_report || done == total) {
            log("dataset " + ax + ": " + std::to_string(done) + "/" + std::to_string(total) + " states");
            next_report = done + total / 4;
          }
        });
    const Dataset& d = *datasets[a];
    log("dataset " + ax + ": kept " + std::to_string(d.kept) + " of " + std::to_string(d.sampled) +
        " states; excluded " + std::to_string(d.excluded()) + " (infeasible " +
        std::to_string(d.excluded_infeasible) + ", bound-limited " + std::to_string(d.excluded_inexact) +
        ", at pbar = 0 " + std::to_string(d.excluded_equilibrium) + ") in " + FormatFixed(SecondsSince(t0), 2) + " s");
    if (d.kept < 2) throw InputError("dataset " + ax + ": fewer than 2 valid states; widen the RoI or input bounds");
  }

  // 2. Training, one network per axis; the two run in parallel when threads >= 2 (each is
  // single-threaded and seeded, so the weights do not depend on this).
  TrainResult results[2];
  auto train = [&](int a) {
    const auto t0 = std::chrono::steady_clock::now();
    const Problem& p = problems[a];
    const Dataset& d = *datasets[a];
    const std::vector<int> pin = p.PolicyInputs();
    Eigen::MatrixXd in(static_cast<Eigen::Index>(pin.size()), d.size());
    Eigen::VectorXd lo(in.rows()), hi(in.rows());
    for (std::size_t j = 0; j < pin.size(); ++j) {
      in.row(static_cast<Eigen::Index>(j)) = d.x.row(pin[j]);
      lo(static_cast<Eigen::Index>(j)) = p.roi_lo(pin[j]);
      hi(static_cast<Eigen::Index>(j)) = p.roi_hi(pin[j]);
    }
    const std::string ax = AxisName(axes[a]);
    const int every = std::max(1, cfg.training.epochs / 10);
    results[a] = TrainNetwork(in, d.u, lo, hi, cfg.training, DeriveSeed(seed, 200 + a),
                              [&](int e, int n, double tl, double vl) {
                                if (e % every == 0 || e == n || e == 1)
                                  log("train " + ax + ": epoch " + std::to_string(e) + "/" + std::to_string(n) +
                                      "  loss " + FormatDouble(tl).substr(0, 10) + "  validation " +
                                      FormatDouble(vl).substr(0, 10));
                              });
    results[a].net.name = ax;
    results[a].net.input_names = p.PolicyInputNames();
    results[a].net.output_names = p.input_names;
    log("train " + ax + ": done in " + FormatFixed(SecondsSince(t0), 2) + " s");
  };
  if (cfg.threads >= 2) {
    std::exception_ptr err[2];
    std::thread ty([&] {
      try {
        train(1);
      } catch (...) {
        err[1] = std::current_exception();
      }
    });
    try {
      train(0);
    } catch (...) {
      err[0] = std::current_exception();
    }
    ty.join();
    for (auto& e : err)
      if (e) std::rethrow_exception(e);
  } else {
    train(0);
    train(1);
  }

  // 3. The policy document.
  PolicyFile f;
  f.problem = {{"name", kPaperIbvsProblemName},
               {"description", "IBVS interception, Ke et al.: per-axis networks (pbar, v_z, c_z) -> v"},
               {"axes", {{"x", AxisProblemJson(problems[0], Axis::kX)},
                         {"y", AxisProblemJson(problems[1], Axis::kY)}}}};
  f.config = ToJson(cfg);
  for (int a = 0; a < 2; ++a) {
    const std::string ax = AxisName(axes[a]);
    f.networks[ax] = results[a].net;
    f.training[ax] = {{"loss", cfg.training.loss},
                      {"loss_units", "normalised outputs"},
                      {"loss_curve", results[a].train_loss},
                      {"validation_curve", results[a].validation_loss},
                      {"train_points", results[a].train_points},
                      {"validation_points", results[a].validation_points},
                      {"dataset", DatasetStats(*datasets[a], 0)}};
  }
  out.policy = PolicyFileToJson(f);
  return out;
}

}  // namespace isim::policy::method
