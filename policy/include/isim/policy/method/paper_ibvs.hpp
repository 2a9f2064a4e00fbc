// The paper's case study (section "Training of interception policy"): two axis problems built on
// the reduced image Jacobian (Eq. imageJacobianMatrix_small), V = pbar^2 / 2, D from
// Eq. derived_Lyapunov, W = w_gain pbar^2, eta = 2, RoI of Tab. ROIrange, and the pipeline
// functions behind `interceptsim train | verify | particle`.
//
// Axis problems (states with units; the network sees the first three):
//   x: (pbar_x, v_z_mps, c_z_m, omega_y_radps) --v_x_mps-->
//      D_x = pbar_x (-v_x/c_z + v_z pbar_x/c_z - (1 + pbar_x^2) omega_y)
//   y: (pbar_y, v_z_mps, c_z_m, omega_y_radps, pbar_x) --v_y_mps-->
//      D_y = pbar_y (-v_y/c_z + v_z pbar_y/c_z - pbar_x pbar_y omega_y)
// pbar_x is a state of the y problem because D_y depends on it through omega_y; it is exogenous
// there (its rate depends on the x policy) and does not enter D_y's dV/dx (dV_y/dpbar_x = 0).
//
// Input bounds: the paper does not bound v_x, v_y. The default +-150 m/s is chosen so that the
// bounds never bind in the RoI (the exact solution needs |u| <= |pbar| (v_z + eta c_z) +
// c_z (1 + pbar^2) |omega_y| <= 135 m/s), which reproduces the paper's D map (violations only near
// pbar = 0). Tighter bounds (e.g. +-15 m/s, a multicopter's speed) are a config change; the
// search then keeps D < 0 at the bound where it can and excludes the rest.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "isim/policy/method/dataset.hpp"
#include "isim/policy/method/particle.hpp"
#include "isim/policy/method/policy_file.hpp"
#include "isim/policy/method/problem.hpp"
#include "isim/policy/method/training.hpp"
#include "isim/policy/method/verification.hpp"
#include "isim/base/serialize.hpp"

namespace isim::policy::method {

// The "problem.name" of case-study policy files.
inline constexpr const char* kPaperIbvsProblemName = "paper_ibvs";

enum class Axis { kX, kY };
const char* AxisName(Axis a);  // "x" / "y"

struct PaperIbvsRoi {  // Tab. ROIrange; each entry [lo, hi]
  std::vector<double> pbar = {-1, 1};               // both image axes (-)
  std::vector<double> omega_y_radps = {-0.2, 0.2};  // gimbal yaw rate
  std::vector<double> v_z_mps = {0.1, 15};          // speed along the optical axis
  std::vector<double> c_z_m = {0.5, 50};            // object distance (> 0)

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("pbar", &pbar);
    a->Visit("omega_y_radps", &omega_y_radps);
    a->Visit("v_z_mps", &v_z_mps);
    a->Visit("c_z_m", &c_z_m);
  }
};

struct PaperIbvsInputBounds {  // [lo, hi] per input, m/s
  std::vector<double> v_x_mps = {-150, 150};
  std::vector<double> v_y_mps = {-150, 150};

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("v_x_mps", &v_x_mps);
    a->Visit("v_y_mps", &v_y_mps);
  }
};

struct PaperIbvsProblemConfig {
  double eta = 2.0;     // Eq. Lyapunov_condition
  double w_gain = 1.0;  // W = w_gain * pbar^2 (the paper: 1)
  PaperIbvsRoi roi;
  PaperIbvsInputBounds input_bounds;

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("eta", &eta, Bounds::Positive());
    a->Visit("w_gain", &w_gain, Bounds::Positive());
    a->Visit("roi", &roi);
    a->Visit("input_bounds", &input_bounds);
  }
};

// A 2-D map (pbar vs c_z) at fixed other states.
struct PaperIbvsSlice {
  double v_z_mps = 15;
  double omega_y_radps = 0;
  double pbar_other = 0;  // pbar_x on the y-axis maps (enters D_y through omega_y)

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("v_z_mps", &v_z_mps);
    a->Visit("omega_y_radps", &omega_y_radps);
    a->Visit("pbar_other", &pbar_other);
  }
};

struct PaperIbvsVerifyConfig {
  // The paper's check: the RoI's (pbar, c_z) plane at v_z = 15 m/s, omega_y = 0.
  PaperIbvsSlice reference;
  std::vector<int> reference_resolution = {1000, 1000};  // pbar, c_z: 1e6 points per axis
  // The whole RoI: pbar, v_z, c_z, omega_y, pbar_other (the last for the y axis only).
  std::vector<int> full_roi_resolution = {100, 30, 100, 5, 5};
  std::vector<int> map_resolution = {200, 200};  // pbar, c_z for the CSV/PNG maps (even: no pbar = 0)
  std::vector<PaperIbvsSlice> maps = {{15, 0, 0}, {15, 0.2, 0.5}, {5, 0, 0}};

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("reference", &reference);
    a->Visit("reference_resolution", &reference_resolution, Bounds::Closed(2, 1e5));
    a->Visit("full_roi_resolution", &full_roi_resolution, Bounds::Closed(1, 1e5));
    a->Visit("map_resolution", &map_resolution, Bounds::Closed(2, 1e5));
    a->Visit("maps", &maps);
  }
};

struct PaperIbvsConfig {
  int seed = 1;     // every generator derives from it (dataset, split, init, batches)
  int threads = 2;  // worker threads; results do not depend on it
  PaperIbvsProblemConfig problem;
  DatasetConfig dataset;  // grid counts: pbar, v_z, c_z, omega_y, pbar_other (y only)
  TrainingConfig training;
  PaperIbvsVerifyConfig verify;
  ParticleConfig particle;

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("seed", &seed, Bounds::NonNegative());
    a->Visit("threads", &threads, Bounds::Closed(1, 256));
    a->Visit("problem", &problem);
    a->Visit("dataset", &dataset);
    a->Visit("training", &training);
    a->Visit("verify", &verify);
    a->Visit("particle", &particle);
  }
};

// Cross-field checks; isim::InputError "key 'problem.roi.c_z_m': ..." naming the key.
void Validate(const PaperIbvsConfig& cfg);

// The axis problem (validated).
Problem MakePaperIbvsProblem(const PaperIbvsProblemConfig& cfg, Axis axis);

// The dataset config for one axis (grid counts cut to the axis' states).
DatasetConfig AxisDatasetConfig(const DatasetConfig& cfg, Axis axis);

// Progress and log lines (stderr in the CLI). Called from one thread at a time.
using LogFn = std::function<void(const std::string&)>;

struct PaperTrainOutput {
  nlohmann::json policy;  // the policy document (PolicyFileToJson form)
  Dataset dataset_x, dataset_y;
};

// Dataset search and training for both axes. Deterministic for a config (whatever `threads`).
PaperTrainOutput TrainPaperIbvs(const PaperIbvsConfig& cfg, const LogFn& log = nullptr);

// The config a policy file was trained with (its "config" section).
PaperIbvsConfig ConfigFromPolicy(const PolicyFile& file);

// What verification and the particle simulation return (the method writes no files): the
// result document and the CSV tables it names by file name (its "csv" entries), in order.
struct MethodOutput {
  nlohmann::json doc;
  std::vector<std::pair<std::string, std::string>> csv_files;  // (file name, CSV text)
};

// Verification: the verify.json document (without plot entries) and the D-map CSVs.
MethodOutput VerifyPaperIbvs(const PolicyFile& file, const PaperIbvsConfig& cfg, const LogFn& log = nullptr);

// The simplified simulation for every initial state, policy fed the true c_z and the fixed one:
// the particle.json document, the trajectory CSVs and the D-map CSVs.
MethodOutput RunPaperParticle(const PolicyFile& file, const PaperIbvsConfig& cfg, const LogFn& log = nullptr);

// The verification grid of an axis at a slice (pbar and c_z free) or over the full RoI.
StateGrid PaperSliceGrid(const PaperIbvsProblemConfig& cfg, Axis axis, const PaperIbvsSlice& s,
                         int n_pbar, int n_cz, const std::string& name);
StateGrid PaperFullGrid(const PaperIbvsProblemConfig& cfg, Axis axis, const std::vector<int>& res);

// Throws isim::InputError unless the network takes the problem's policy inputs and gives its inputs.
void CheckNetworkFitsProblem(const MlpSpec& net, const Problem& p);

// A BatchPolicy from one network; `fixed_c_z_m` > 0 feeds that distance instead of the state's.
BatchPolicy NetworkBatchPolicy(const MlpSpec& net, double fixed_c_z_m = 0);

}  // namespace isim::policy::method
