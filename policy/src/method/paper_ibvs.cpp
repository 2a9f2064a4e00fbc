#include "isim/policy/method/paper_ibvs.hpp"

#include <chrono>
#include <cmath>
#include <memory>
#include <mutex>
#include <sstream>
#include <thread>

#include "isim/base/json_archive.hpp"
#include "isim/base/format.hpp"
#include "isim/base/errors.hpp"
#include "isim/base/stopwatch.hpp"
#include "isim/render/image_kinematics.hpp"
#include "isim/policy/method/paper_ibvs_certify.hpp"

namespace isim::policy::method {

const char* AxisName(Axis a) { return a == Axis::kX ? "x" : "y"; }

namespace {

[[noreturn]] void BadKey(const std::string& key, const std::string& msg) {
  throw InputError("key '" + key + "': " + msg);
}

std::string RangeText(const std::vector<double>& r) {
  std::string s = "[";
  for (std::size_t i = 0; i < r.size(); ++i) s += (i ? ", " : "") + FormatDouble(r[i]);
  return s + "]";
}

void CheckRange(const std::vector<double>& r, const std::string& key) {
  if (r.size() != 2) BadKey(key, "needs [lo, hi], got " + RangeText(r));
  if (!std::isfinite(r[0]) || !std::isfinite(r[1]) || !(r[0] < r[1]))
    BadKey(key, "empty range " + RangeText(r) + " (need lo < hi)");
}

void CheckInside(double v, const std::vector<double>& r, const std::string& key) {
  if (!(v >= r[0] && v <= r[1]))
    BadKey(key, FormatDouble(v) + " is outside the RoI " + RangeText(r));
}

void CheckCounts(const std::vector<int>& c, std::size_t n, const std::string& key) {
  if (c.size() != n)
    BadKey(key, "needs " + std::to_string(n) + " counts, got " + std::to_string(c.size()));
}


}  // namespace

void Validate(const PaperIbvsConfig& cfg) {
  const auto& pr = cfg.problem;
  if (!(pr.eta > 0) || !std::isfinite(pr.eta))
    BadKey("problem.eta", "must be a finite number > 0, got " + FormatDouble(pr.eta));
  if (!(pr.w_gain > 0) || !std::isfinite(pr.w_gain))
    BadKey("problem.w_gain", "W = w_gain * pbar^2 must be positive for pbar != 0, so w_gain must "
                             "be > 0; got " + FormatDouble(pr.w_gain));
  CheckRange(pr.roi.pbar, "problem.roi.pbar");
  CheckRange(pr.roi.omega_y_radps, "problem.roi.omega_y_radps");
  CheckRange(pr.roi.v_z_mps, "problem.roi.v_z_mps");
  CheckRange(pr.roi.c_z_m, "problem.roi.c_z_m");
  if (!(pr.roi.c_z_m[0] > 0)) BadKey("problem.roi.c_z_m", "object distance must be > 0 (D has 1/c_z)");
  CheckRange(pr.input_bounds.v_x_mps, "problem.input_bounds.v_x_mps");
  CheckRange(pr.input_bounds.v_y_mps, "problem.input_bounds.v_y_mps");
  if (cfg.dataset.sampling == "grid") CheckCounts(cfg.dataset.grid, 5, "dataset.grid");
  if (cfg.training.hidden_layers.empty()) BadKey("training.hidden_layers", "needs at least one layer");
  if (cfg.training.learning_rate_final > cfg.training.learning_rate)
    BadKey("training.learning_rate_final", "must not exceed learning_rate");
  const auto& v = cfg.verify;
  CheckCounts(v.reference_resolution, 2, "verify.reference_resolution");
  CheckCounts(v.full_roi_resolution, 5, "verify.full_roi_resolution");
  CheckCounts(v.map_resolution, 2, "verify.map_resolution");
  auto check_slice = [&](const PaperIbvsSlice& s, const std::string& key) {
    CheckInside(s.v_z_mps, pr.roi.v_z_mps, key + ".v_z_mps");
    CheckInside(s.omega_y_radps, pr.roi.omega_y_radps, key + ".omega_y_radps");
    CheckInside(s.pbar_other, pr.roi.pbar, key + ".pbar_other");
  };
  check_slice(v.reference, "verify.reference");
  for (std::size_t i = 0; i < v.maps.size(); ++i) check_slice(v.maps[i], "verify.maps[" + std::to_string(i) + "]");
  const auto& pc = cfg.particle;
  if (pc.initial_states.empty()) BadKey("particle.initial_states", "needs at least one state");
  for (std::size_t i = 0; i < pc.initial_states.size(); ++i)
    if (!(pc.initial_states[i].c_z_m > pc.c_z_stop_m))
      BadKey("particle.initial_states[" + std::to_string(i) + "].c_z_m",
             "must exceed particle.c_z_stop_m (" + FormatDouble(pc.c_z_stop_m) + ")");
  MakePaperIbvsProblem(pr, Axis::kX);
  MakePaperIbvsProblem(pr, Axis::kY);
}

Problem MakePaperIbvsProblem(const PaperIbvsProblemConfig& cfg, Axis axis) {
  CheckRange(cfg.roi.pbar, "problem.roi.pbar");
  CheckRange(cfg.roi.omega_y_radps, "problem.roi.omega_y_radps");
  CheckRange(cfg.roi.v_z_mps, "problem.roi.v_z_mps");
  CheckRange(cfg.roi.c_z_m, "problem.roi.c_z_m");
  CheckRange(cfg.input_bounds.v_x_mps, "problem.input_bounds.v_x_mps");
  CheckRange(cfg.input_bounds.v_y_mps, "problem.input_bounds.v_y_mps");
  Problem p;
  const double wg = cfg.w_gain;
  p.eta = cfg.eta;
  p.policy_inputs = {0, 1, 2};
  const auto& r = cfg.roi;
  if (axis == Axis::kX) {
    p.name = "paper_ibvs_x";
    p.state_names = {"pbar_x", "v_z_mps", "c_z_m", "omega_y_radps"};
    p.input_names = {"v_x_mps"};
    p.roi_lo = Eigen::Vector4d(r.pbar[0], r.v_z_mps[0], r.c_z_m[0], r.omega_y_radps[0]);
    p.roi_hi = Eigen::Vector4d(r.pbar[1], r.v_z_mps[1], r.c_z_m[1], r.omega_y_radps[1]);
    p.u_lo = Eigen::VectorXd::Constant(1, cfg.input_bounds.v_x_mps[0]);
    p.u_hi = Eigen::VectorXd::Constant(1, cfg.input_bounds.v_x_mps[1]);
    // Eq. imageJacobianMatrix_small, first row; c_z' = -v_z; v_z and omega_y held.
    p.f = [](const Eigen::VectorXd& x, const Eigen::VectorXd& u, Eigen::VectorXd* xd) {
      const double px = x(0), vz = x(1), cz = x(2), wy = x(3);
      (*xd)(0) = render::ImageRateX(px, u(0), vz, cz, wy);
      (*xd)(1) = 0;
      (*xd)(2) = -vz;
      (*xd)(3) = 0;
    };
  } else {
    p.name = "paper_ibvs_y";
    p.state_names = {"pbar_y", "v_z_mps", "c_z_m", "omega_y_radps", "pbar_x"};
    p.input_names = {"v_y_mps"};
    p.roi_lo.resize(5);
    p.roi_hi.resize(5);
    p.roi_lo << r.pbar[0], r.v_z_mps[0], r.c_z_m[0], r.omega_y_radps[0], r.pbar[0];
    p.roi_hi << r.pbar[1], r.v_z_mps[1], r.c_z_m[1], r.omega_y_radps[1], r.pbar[1];
    p.u_lo = Eigen::VectorXd::Constant(1, cfg.input_bounds.v_y_mps[0]);
    p.u_hi = Eigen::VectorXd::Constant(1, cfg.input_bounds.v_y_mps[1]);
    // Second row; pbar_x is exogenous here (driven by the x policy), its rate does not enter D_y.
    p.f = [](const Eigen::VectorXd& x, const Eigen::VectorXd& u, Eigen::VectorXd* xd) {
      const double py = x(0), vz = x(1), cz = x(2), wy = x(3), px = x(4);
      (*xd)(0) = render::ImageRateY(px, py, u(0), vz, cz, wy);
      (*xd)(1) = 0;
      (*xd)(2) = -vz;
      (*xd)(3) = 0;
      (*xd)(4) = 0;
    };
  }
  // V = pbar^2 / 2 on the axis' own image coordinate (state 0); W = w_gain pbar^2.
  p.V = [](const Eigen::VectorXd& x) { return 0.5 * x(0) * x(0); };
  p.dVdx = [](const Eigen::VectorXd& x, Eigen::VectorXd* g) {
    g->setZero();
    (*g)(0) = x(0);
  };
  p.W = [wg](const Eigen::VectorXd& x) { return wg * x(0) * x(0); };
  p.dDdu = [](const Eigen::VectorXd& x, const Eigen::VectorXd&, Eigen::VectorXd* g) {
    (*g)(0) = -x(0) / x(2);
  };
  p.certify = PaperIbvsDBounding(axis);
  ValidateProblem(p, "problem");
  return p;
}

DatasetConfig AxisDatasetConfig(const DatasetConfig& cfg, Axis axis) {
  DatasetConfig d = cfg;
  if (d.sampling == "grid" && axis == Axis::kX && d.grid.size() == 5) d.grid.resize(4);
  return d;
}

StateGrid PaperSliceGrid(const PaperIbvsProblemConfig& cfg, Axis axis, const PaperIbvsSlice& s,
                         int n_pbar, int n_cz, const std::string& name) {
  const Problem p = MakePaperIbvsProblem(cfg, axis);
  StateGrid g;
  g.name = name;
  g.lo = p.roi_lo;
  g.hi = p.roi_hi;
  g.counts.assign(static_cast<std::size_t>(p.state_dim()), 1);
  g.counts[0] = n_pbar;
  g.counts[2] = n_cz;
  g.lo(1) = g.hi(1) = s.v_z_mps;
  g.lo(3) = g.hi(3) = s.omega_y_radps;
  if (axis == Axis::kY) g.lo(4) = g.hi(4) = s.pbar_other;
  return g;
}

StateGrid PaperFullGrid(const PaperIbvsProblemConfig& cfg, Axis axis, const std::vector<int>& res) {
  const Problem p = MakePaperIbvsProblem(cfg, axis);
  StateGrid g;
  g.name = std::string("full_roi_") + AxisName(axis);
  g.lo = p.roi_lo;
  g.hi = p.roi_hi;
  g.counts.assign(res.begin(), res.begin() + p.state_dim());
  for (int d = 0; d < p.state_dim(); ++d)
    if (g.counts[static_cast<std::size_t>(d)] == 1) g.hi(d) = g.lo(d) = 0.5 * (p.roi_lo(d) + p.roi_hi(d));
  return g;
}

BatchPolicy NetworkBatchPolicy(const MlpSpec& net, double fixed_c_z_m) {
  auto eval = std::make_shared<const MlpEvaluator>(net);
  int cz_row = -1;
  for (std::size_t i = 0; i < net.input_names.size(); ++i)
    if (net.input_names[i] == "c_z_m") cz_row = static_cast<int>(i);
  if (fixed_c_z_m > 0 && cz_row < 0)
    throw InputError("network '" + net.name + "' has no c_z_m input to fix");
  return [eval, cz_row, fixed_c_z_m](const Eigen::MatrixXd& in) {
    if (fixed_c_z_m > 0) {
      Eigen::MatrixXd m = in;
      m.row(cz_row).setConstant(fixed_c_z_m);
      return eval->EvalBatch(m);
    }
    return eval->EvalBatch(in);
  };
}

PaperIbvsConfig ConfigFromPolicy(const PolicyFile& file) {
  // find(), not value(): "problem" may be any JSON value, its "name" too (value() throws type_error).
  const auto name = file.problem.find("name");
  if (name == file.problem.end() || !name->is_string() || name->get<std::string>() != kPaperIbvsProblemName)
    throw InputError(file.source + ": key 'problem.name': policy was not trained for the '" +
                     std::string(kPaperIbvsProblemName) + "' problem, the one whose model (and, for certify, bounding "
                     "of D) the method's commands know");
  PaperIbvsConfig cfg = FromJson<PaperIbvsConfig>(file.config, file.source + " (config)");
  Validate(cfg);
  return cfg;
}

namespace {

nlohmann::json ClusterJson(const ViolationCluster& c, const std::vector<std::string>& names,
                           long long samples) {
  nlohmann::json j;
  j["cells"] = c.cells;
  j["fraction_of_samples"] = samples ? static_cast<double>(c.cells) / samples : 0.0;
  if (c.cells == 0) return j;
  nlohmann::json bbox, centroid;
  for (std::size_t i = 0; i < names.size(); ++i) {
    bbox[names[i]] = {c.bbox_lo(static_cast<Eigen::Index>(i)), c.bbox_hi(static_cast<Eigen::Index>(i))};
    centroid[names[i]] = c.centroid(static_cast<Eigen::Index>(i));
  }
  j["bbox"] = bbox;
  j["centroid"] = centroid;
  j["max_D"] = c.max_D;
  j["max_abs_pbar"] = std::max(std::abs(c.bbox_lo(0)), std::abs(c.bbox_hi(0)));
  return j;
}

nlohmann::json ResultJson(const VerifyResult& r, bool per_index, const StateGrid& g) {
  nlohmann::json j;
  j["samples"] = r.samples;
  j["equilibrium_points_skipped"] = r.equilibrium;
  j["violations"] = r.violations;
  j["violation_fraction"] = r.violation_fraction;
  j["min_D"] = r.min_D;
  j["max_D"] = r.max_D;
  j["clusters"] = r.clusters;
  j["largest_violation_region"] = ClusterJson(r.largest, r.state_names, r.samples);
  if (r.violations > 0) {
    nlohmann::json bb;
    for (std::size_t i = 0; i < r.state_names.size(); ++i)
      bb[r.state_names[i]] = {r.violation_bbox_lo(static_cast<Eigen::Index>(i)),
                              r.violation_bbox_hi(static_cast<Eigen::Index>(i))};
    j["all_violations_bbox"] = bb;
  }
  nlohmann::json grid;
  for (std::size_t i = 0; i < r.state_names.size(); ++i)
    grid[r.state_names[i]] = {{"lo", g.lo(static_cast<Eigen::Index>(i))},
                              {"hi", g.hi(static_cast<Eigen::Index>(i))},
                              {"count", g.counts[i]}};
  j["grid"] = grid;
  if (per_index) {
    nlohmann::json per;
    for (std::size_t d = 0; d < r.state_names.size(); ++d) {
      if (g.counts[d] == 1) continue;
      nlohmann::json rows = nlohmann::json::array();
      for (std::size_t i = 0; i < r.per_index[d].size(); ++i) {
        const auto& [n, v] = r.per_index[d][i];
        rows.push_back({{"value", g.Value(static_cast<int>(d), static_cast<int>(i))},
                        {"samples", n},
                        {"violation_fraction", n ? static_cast<double>(v) / n : 0.0}});
      }
      per[r.state_names[d]] = rows;
    }
    j["per_slice"] = per;
  }
  return j;
}

// CSV of a 2-D map: pbar, c_z, D, V, u (one row per grid point, pbar fastest).
std::string MapCsv(const Problem& p, const StateGrid& g, const VerifyResult& r) {
  std::ostringstream os;
  os << p.state_names[0] << "," << p.state_names[2] << ",D,V," << p.input_names[0] << "\n";
  Eigen::VectorXd x(p.state_dim());
  for (long long cell = 0; cell < g.size(); ++cell) {
    const int i0 = static_cast<int>(cell % g.counts[0]);
    const int i2 = static_cast<int>(cell / g.counts[0] % g.counts[2]);
    const double pb = g.Value(0, i0), cz = g.Value(2, i2);
    os << FormatDouble(pb) << "," << FormatDouble(cz) << "," << FormatDouble(r.D(cell)) << ","
       << FormatDouble(0.5 * pb * pb) << "," << FormatDouble(r.u(0, cell)) << "\n";
  }
  return os.str();
}

nlohmann::json SliceJson(const PaperIbvsSlice& s) {
  return {{"v_z_mps", s.v_z_mps}, {"omega_y_radps", s.omega_y_radps}, {"pbar_other", s.pbar_other}};
}

}  // namespace

void CheckNetworkFitsProblem(const MlpSpec& net, const Problem& p) {
  if (net.input_names != p.PolicyInputNames() || net.output_names != p.input_names)
    throw InputError("network '" + net.name + "' does not take the inputs of problem " + p.name);
}

MethodOutput VerifyPaperIbvs(const PolicyFile& file, const PaperIbvsConfig& cfg, const LogFn& log) {
  Validate(cfg);
  const auto t0 = std::chrono::steady_clock::now();
  const auto& vc = cfg.verify;
  MethodOutput out;
  nlohmann::json& doc = out.doc;
  doc["policy"] = file.source;
  doc["violation_fraction_scope"] =
      "RoI plane (pbar, c_z_m) at v_z_mps=" + FormatDouble(vc.reference.v_z_mps) +
      ", omega_y_radps=" + FormatDouble(vc.reference.omega_y_radps) +
      ", pbar_other=" + FormatDouble(vc.reference.pbar_other) +
      " (the paper's check); full_roi holds the whole RoI";
  doc["reference"] = SliceJson(vc.reference);
  nlohmann::json maps = nlohmann::json::array();
  for (Axis axis : {Axis::kX, Axis::kY}) {
    const std::string ax = AxisName(axis);
    const Problem p = MakePaperIbvsProblem(cfg.problem, axis);
    const MlpSpec& net = file.Network(ax);
    CheckNetworkFitsProblem(net, p);
    const BatchPolicy pol = NetworkBatchPolicy(net);
    const StateGrid rg = PaperSliceGrid(cfg.problem, axis, vc.reference, vc.reference_resolution[0],
                                        vc.reference_resolution[1], "reference_" + ax);
    const VerifyResult ref = VerifyGrid(p, pol, rg, cfg.threads);
    doc["violation_fraction"][ax] = ref.violation_fraction;
    doc["samples"][ax] = ref.samples;
    doc["largest_violation_region"][ax] = ClusterJson(ref.largest, ref.state_names, ref.samples);
    doc["reference_detail"][ax] = ResultJson(ref, false, rg);
    if (log)
      log("verify " + ax + ": reference plane " + std::to_string(ref.samples) + " samples, violation " +
          FormatFixed(100 * ref.violation_fraction, 3) + " %, largest region " +
          std::to_string(ref.largest.cells) + " cells, |pbar| <= " +
          (ref.largest.cells ? FormatFixed(std::max(std::abs(ref.largest.bbox_lo(0)), std::abs(ref.largest.bbox_hi(0))), 4) : "-"));
    const StateGrid fg = PaperFullGrid(cfg.problem, axis, vc.full_roi_resolution);
    const VerifyResult full = VerifyGrid(p, pol, fg, cfg.threads);
    doc["full_roi"][ax] = ResultJson(full, true, fg);
    if (log)
      log("verify " + ax + ": full RoI " + std::to_string(full.samples) + " samples, violation " +
          FormatFixed(100 * full.violation_fraction, 3) + " %");
    for (std::size_t i = 0; i < vc.maps.size(); ++i) {
      const std::string name = "map_" + ax + "_" + std::to_string(i + 1);
      const StateGrid mg = PaperSliceGrid(cfg.problem, axis, vc.maps[i], vc.map_resolution[0],
                                          vc.map_resolution[1], name);
      const VerifyResult mr = VerifyGrid(p, pol, mg, cfg.threads, true);
      out.csv_files.emplace_back(name + ".csv", MapCsv(p, mg, mr));
      nlohmann::json mj = SliceJson(vc.maps[i]);
      mj["axis"] = ax;
      mj["name"] = name;
      mj["csv"] = name + ".csv";
      mj["pbar"] = p.state_names[0];
      mj["input"] = p.input_names[0];
      mj["samples"] = mr.samples;
      mj["violation_fraction"] = mr.violation_fraction;
      maps.push_back(mj);
    }
  }
  doc["maps"] = maps;
  doc["wall_time_s"] = SecondsSince(t0);
  return out;
}

MethodOutput RunPaperParticle(const PolicyFile& file, const PaperIbvsConfig& cfg, const LogFn& log) {
  Validate(cfg);
  const ParticleConfig& pc = cfg.particle;
  IbvsNetworkPolicy policy(file);
  const LateralCommand cmd = [&policy](double px, double py, double vz, double cz) {
    return policy.Command(px, py, vz, cz);
  };
  MethodOutput out;
  nlohmann::json& doc = out.doc;
  doc["policy"] = file.source;
  doc["model"] = "Eq. partcle_sim_model, RK4";
  doc["v_z_mps"] = pc.v_z_mps;
  doc["omega_y_radps"] = pc.omega_y_radps;
  doc["c_z_stop_m"] = pc.c_z_stop_m;
  doc["fixed_c_z_m"] = pc.fixed_c_z_m;
  nlohmann::json runs = nlohmann::json::array();
  nlohmann::json summary;
  for (const bool fixed : {false, true}) {
    const std::string mode = fixed ? "fixed" : "true";
    double max_px = 0, max_py = 0, max_p = 0, sum_p = 0;
    bool all_ok = true;
    for (std::size_t i = 0; i < pc.initial_states.size(); ++i) {
      const ParticleRun run = SimulateParticle(pc, pc.initial_states[i], cmd, fixed, static_cast<int>(i + 1));
      const std::string csv = "traj_" + mode + "_" + std::to_string(i + 1) + ".csv";
      std::ostringstream os;
      os << "t_s,c_z_m,pbar_x,pbar_y,v_x_mps,v_y_mps\n";
      for (const auto& s : run.samples)
        os << FormatDouble(s.t_s) << "," << FormatDouble(s.c_z_m) << "," << FormatDouble(s.pbar_x) << ","
           << FormatDouble(s.pbar_y) << "," << FormatDouble(s.v_x_mps) << "," << FormatDouble(s.v_y_mps) << "\n";
      out.csv_files.emplace_back(csv, os.str());
      const double fp = std::hypot(run.final_abs_px, run.final_abs_py);
      // |pbar| on the way in (linear interpolation in c_z), to compare convergence, not only
      // the end point.
      nlohmann::json on_the_way;
      for (const double cz : {10.0, 5.0, 2.0, 1.0}) {
        for (std::size_t k = 1; k < run.samples.size(); ++k) {
          const auto& a = run.samples[k - 1];
          const auto& b = run.samples[k];
          if (a.c_z_m >= cz && b.c_z_m <= cz && a.c_z_m > b.c_z_m) {
            const double w = (a.c_z_m - cz) / (a.c_z_m - b.c_z_m);
            on_the_way[FormatFixed(cz, 0)] = std::hypot(a.pbar_x + w * (b.pbar_x - a.pbar_x),
                                                  a.pbar_y + w * (b.pbar_y - a.pbar_y));
            break;
          }
        }
      }
      runs.push_back({{"index", run.index},
                      {"c_z_mode", mode},
                      {"initial", {{"c_z_m", run.init.c_z_m}, {"pbar_x", run.init.pbar_x}, {"pbar_y", run.init.pbar_y}}},
                      {"final_c_z_m", run.samples.back().c_z_m},
                      {"final_abs_px", run.final_abs_px},
                      {"final_abs_py", run.final_abs_py},
                      {"final_abs_p", fp},
                      {"abs_p_at_c_z_m", on_the_way},
                      {"status", run.status},
                      {"csv", csv}});
      all_ok = all_ok && run.status == "ok";
      max_px = std::max(max_px, run.final_abs_px);
      max_py = std::max(max_py, run.final_abs_py);
      max_p = std::max(max_p, fp);
      sum_p += fp;
      if (log)
        log("particle " + mode + " c_z, state " + std::to_string(i + 1) + ": |pbar_x| = " +
            FormatFixed(run.final_abs_px, 5) + ", |pbar_y| = " + FormatFixed(run.final_abs_py, 5) + " at c_z = " +
            FormatDouble(pc.c_z_stop_m) + " m" + (run.status == "ok" ? "" : " (" + run.status + ")"));
    }
    summary[mode] = {{"max_final_abs_px", max_px}, {"max_final_abs_py", max_py},
                     {"max_final_abs_p", max_p},
                     {"mean_final_abs_p", sum_p / static_cast<double>(pc.initial_states.size())},
                     {"all_ok", all_ok}};
  }
  summary["fixed_at_least_as_good"] =
      summary["fixed"]["max_final_abs_p"].get<double>() <= summary["true"]["max_final_abs_p"].get<double>();
  doc["runs"] = runs;
  doc["summary"] = summary;
  // D maps under the trajectories: the policy fed the true c_z, and fed the fixed c_z.
  nlohmann::json maps = nlohmann::json::array();
  const PaperIbvsSlice slice{pc.v_z_mps, pc.omega_y_radps, 0.0};
  for (const bool fixed : {false, true}) {
    const std::string mode = fixed ? "fixed" : "true";
    for (Axis axis : {Axis::kX, Axis::kY}) {
      const std::string ax = AxisName(axis);
      const Problem p = MakePaperIbvsProblem(cfg.problem, axis);
      const MlpSpec& net = file.Network(ax);
      CheckNetworkFitsProblem(net, p);
      PaperIbvsSlice s = slice;
      s.v_z_mps = std::min(std::max(s.v_z_mps, cfg.problem.roi.v_z_mps[0]), cfg.problem.roi.v_z_mps[1]);
      const std::string name = "map_" + mode + "_" + ax;
      const StateGrid g = PaperSliceGrid(cfg.problem, axis, s, cfg.verify.map_resolution[0],
                                         cfg.verify.map_resolution[1], name);
      const VerifyResult r = VerifyGrid(p, NetworkBatchPolicy(net, fixed ? pc.fixed_c_z_m : 0), g, cfg.threads, true);
      out.csv_files.emplace_back(name + ".csv", MapCsv(p, g, r));
      maps.push_back({{"axis", ax}, {"c_z_mode", mode}, {"name", name}, {"csv", name + ".csv"},
                      {"pbar", p.state_names[0]}, {"input", p.input_names[0]},
                      {"violation_fraction", r.violation_fraction}});
    }
  }
  doc["maps"] = maps;
  return out;
}

}  // namespace isim::policy::method
