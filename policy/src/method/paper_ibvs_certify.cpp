// The case study's certificate (paper_ibvs_certify.hpp).
#include "isim/policy/method/paper_ibvs_certify.hpp"

#include <sstream>

#include "isim/base/errors.hpp"
#include "isim/base/format.hpp"
#include "isim/policy/builtin.hpp"
#include "isim/policy/method/certify_output.hpp"
#include "isim/render/image_kinematics.hpp"

namespace isim::policy::method {

DBounding PaperIbvsDBounding(Axis axis) {
  DBounding b;
  b.equilibrium_states = {0};  // V = pbar^2 / 2 on the axis' own image coordinate
  // States: x (pbar_x, v_z, c_z, omega_y); y (pbar_y, v_z, c_z, omega_y, pbar_x).
  b.bound = [axis](const StateBox& box, const std::vector<InputEnclosure>& u, std::vector<double>* score) {
    const int n = static_cast<int>(box.lo.size());
    // The rate on affine forms for u's lower and upper linear bounds (the rate falls as u
    // grows: coefficient -1), and on intervals.
    Affine rate_at_hi, rate_at_lo;
    Interval rate_iv;
    if (axis == Axis::kX) {
      const Affine p = box.Variable(0), v = box.Variable(1), c = box.Variable(2), w = box.Variable(3);
      rate_at_hi = render::DepthScaledImageRateX(p, u[0].upper, v, c, w);
      rate_at_lo = render::DepthScaledImageRateX(p, u[0].lower, v, c, w);
      rate_iv = render::DepthScaledImageRateX(box.Range(0), u[0].range, box.Range(1), box.Range(2), box.Range(3));
    } else {
      const Affine p = box.Variable(0), v = box.Variable(1), c = box.Variable(2), w = box.Variable(3),
                   px = box.Variable(4);
      rate_at_hi = render::DepthScaledImageRateY(px, p, u[0].upper, v, c, w);
      rate_at_lo = render::DepthScaledImageRateY(px, p, u[0].lower, v, c, w);
      rate_iv = render::DepthScaledImageRateY(box.Range(4), box.Range(0), u[0].range, box.Range(1), box.Range(2),
                                              box.Range(3));
    }
    const Interval rate = Intersect(Interval(rate_at_hi.Range().lo, rate_at_lo.Range().hi), rate_iv);
    ISIM_CHECK(!IsEmpty(rate), "PaperIbvsDBounding: the two enclosures of the rate do not overlap (unsound bounds)");
    if (score) {
      score->resize(static_cast<std::size_t>(n));
      for (int k = 0; k < n; ++k) {
        const auto i = static_cast<std::size_t>(k);
        (*score)[i] = 0.5 * (rate_at_hi.a[i].Mag() + rate_at_lo.a[i].Mag());
      }
    }
    return render::LyapunovDerivativeFromDepthScaledRate(box.Range(0), rate, box.Range(2));
  };
  return b;
}

void PaperNnClamps(const MlpSpec& net, Eigen::VectorXd* lo, Eigen::VectorXd* hi) {
  const PaperNnParams nn;
  *lo = Eigen::VectorXd::Constant(net.input_dim(), -kInf);
  *hi = Eigen::VectorXd::Constant(net.input_dim(), kInf);
  for (int j = 0; j < net.input_dim(); ++j) {
    const std::string& name = net.input_names[static_cast<std::size_t>(j)];
    if (name == "v_z_mps") {
      (*lo)(j) = nn.v_z_min_mps;
      (*hi)(j) = nn.v_z_max_mps;
    } else if (name == "c_z_m") {
      (*lo)(j) = nn.c_z_min_m;
      (*hi)(j) = nn.c_z_max_m;
    }
  }
}

CertifyResult CertifyPaperAxis(const PolicyFile& file, const PaperIbvsConfig& cfg, Axis axis,
                               const PaperCertifyOptions& opt) {
  const Problem p = MakePaperIbvsProblem(cfg.problem, axis);
  const MlpSpec& net = file.Network(AxisName(axis));
  CheckNetworkFitsProblem(net, p);
  Eigen::VectorXd lo, hi;
  PaperNnClamps(net, &lo, &hi);
  try {
    return Certify(p, MlpPolicyBound(p, net, lo, hi, opt.bounds), opt.certify);
  } catch (const InputError& e) {  // the options against the file's RoI
    throw InputError(file.source + ": " + e.what());
  }
}

namespace {

const char* SplitName(SplitRule s) { return s == SplitRule::kScore ? "score" : "widest"; }
const char* BoundsName(MlpBoundMethod m) {
  return m == MlpBoundMethod::kIbp ? "ibp" : m == MlpBoundMethod::kCrown ? "crown" : "ibp+crown";
}

// The leaves cut by one of verify's map slices: status, pbar and c_z ranges per row, and the
// area fractions of the slice (outside the excluded strip).
std::string MapCsv(const Problem& p, const CertifyResult& r, const PaperIbvsSlice& s, nlohmann::json* entry) {
  Eigen::VectorXd at = 0.5 * (p.roi_lo + p.roi_hi);
  at(1) = s.v_z_mps;
  at(3) = s.omega_y_radps;
  if (p.state_dim() == 5) at(4) = s.pbar_other;
  const std::vector<SectionRect> rects = Section(r, 0, 2, at);
  std::ostringstream os;
  os << "status," << p.state_names[0] << "_lo," << p.state_names[0] << "_hi," << p.state_names[2] << "_lo,"
     << p.state_names[2] << "_hi\n";
  double area[4] = {0, 0, 0, 0};
  for (const SectionRect& q : rects) {
    os << BoxStatusName(q.status) << "," << FormatDouble(q.x_lo) << "," << FormatDouble(q.x_hi) << ","
       << FormatDouble(q.y_lo) << "," << FormatDouble(q.y_hi) << "\n";
    area[static_cast<int>(q.status)] += (q.x_hi - q.x_lo) * (q.y_hi - q.y_lo);
  }
  // A slice on a split plane (omega_y = 0 is one) cuts the leaves on both sides, and the area
  // fractions count both: they describe the map, the certificate's are in the axis entry.
  const double total = area[0] + area[1] + area[2];
  (*entry)["rectangles"] = rects.size();
  (*entry)["safe_area_fraction"] = total > 0 ? area[0] / total : 0.0;
  (*entry)["violating_area_fraction"] = total > 0 ? area[1] / total : 0.0;
  (*entry)["undecided_area_fraction"] = total > 0 ? area[2] / total : 0.0;
  return os.str();
}

}  // namespace

MethodOutput CertifyPaperIbvs(const PolicyFile& file, const PaperIbvsConfig& cfg, const PaperCertifyOptions& opt,
                              const LogFn& log) {
  Validate(cfg);
  MethodOutput out;
  nlohmann::json& doc = out.doc;
  doc["policy"] = file.source;
  const CertifyOptions& co = opt.certify;
  doc["options"] = {{"epsilon", co.epsilon},   {"max_depth", co.max_depth}, {"time_limit_s", co.time_limit_s},
                    {"jobs", co.jobs},         {"split", SplitName(co.split)}, {"bounds", BoundsName(opt.bounds)}};
  doc["policy_as_flown"] = "paper_nn: v_z_mps clamped to [0.1, 15] m/s and c_z_m to [0.5, 50] m before the network";
  doc["soundness"] =
      "tanh network bounded by IBP and CROWN, D by affine and interval arithmetic on the depth-scaled image rate; "
      "outward rounding (nextafter) on every interval operation, proven error bounds on the matrix products";
  std::vector<CertifyResult> results;
  std::vector<std::pair<std::string, const CertifyResult*>> csv_axes;
  results.reserve(opt.axes.size());
  nlohmann::json maps = nlohmann::json::array();
  for (Axis axis : opt.axes) {
    const std::string ax = AxisName(axis);
    results.push_back(CertifyPaperAxis(file, cfg, axis, opt));
    const CertifyResult& r = results.back();
    doc["axes"][ax] = CertifyJson(r);
    if (log)
      log("certify " + ax + ": safe " + FormatFixed(100 * r.SafeFraction(), 3) + " %, violating " +
          FormatFixed(100 * r.ViolatingFraction(), 3) + " %, undecided " + FormatFixed(100 * r.UndecidedFraction(), 3) +
          " % of the RoI outside |" + r.state_names[0] + "| < " + FormatDouble(co.epsilon) + "; " +
          std::to_string(r.leaves) + " boxes, " + FormatFixed(r.wall_time_s, 1) + " s" +
          (r.time_limit_reached ? " (time limit reached)" : ""));
    const Problem p = MakePaperIbvsProblem(cfg.problem, axis);
    for (std::size_t i = 0; i < cfg.verify.maps.size(); ++i) {
      const std::string name = "certify_map_" + ax + "_" + std::to_string(i + 1);
      nlohmann::json m = {{"axis", ax}, {"name", name}, {"csv", name + ".csv"}, {"pbar", p.state_names[0]},
                          {"v_z_mps", cfg.verify.maps[i].v_z_mps}, {"omega_y_radps", cfg.verify.maps[i].omega_y_radps},
                          {"pbar_other", cfg.verify.maps[i].pbar_other}};
      out.csv_files.emplace_back(name + ".csv", MapCsv(p, r, cfg.verify.maps[i], &m));
      maps.push_back(m);
    }
  }
  for (std::size_t i = 0; i < results.size(); ++i) csv_axes.emplace_back(AxisName(opt.axes[i]), &results[i]);
  out.csv_files.emplace_back("boxes.csv", BoxesCsv(csv_axes));
  doc["boxes_csv"] = "boxes.csv";
  doc["maps"] = maps;
  return out;
}

}  // namespace isim::policy::method
