// Result files of a certification (certify_output.hpp).
#include "isim/policy/method/certify_output.hpp"

#include <map>
#include <sstream>

#include "isim/base/format.hpp"

namespace isim::policy::method {

namespace {

nlohmann::json BoxJson(const CertifyResult& r, const Eigen::VectorXd& lo, const Eigen::VectorXd& hi) {
  nlohmann::json j = nlohmann::json::object();
  for (int d = 0; d < r.dim(); ++d) j[r.state_names[static_cast<std::size_t>(d)]] = {lo(d), hi(d)};
  return j;
}

nlohmann::json RegionJson(const CertifyResult& r, const CertifyRegion& g) {
  nlohmann::json j;
  j["boxes"] = g.boxes;
  j["fraction"] = g.fraction;
  j["violating_fraction"] = g.violating_fraction;
  j["undecided_fraction"] = g.fraction - g.violating_fraction;
  if (g.boxes == 0) return j;
  j["bbox"] = BoxJson(r, g.bbox_lo, g.bbox_hi);
  nlohmann::json names = nlohmann::json::array();
  for (int i : r.equilibrium_states) names.push_back(r.state_names[static_cast<std::size_t>(i)]);
  j["distance_from_equilibrium"] = {{"min", g.min_distance}, {"max", g.max_distance}, {"of", names},
                                    {"norm", "max over the equilibrium states of |x|"}};
  return j;
}

}  // namespace

nlohmann::json CertifyJson(const CertifyResult& r) {
  nlohmann::json j;
  j["problem"] = r.problem;
  j["safe_fraction"] = r.SafeFraction();
  j["violating_fraction"] = r.ViolatingFraction();
  j["undecided_fraction"] = r.UndecidedFraction();
  j["fractions_of"] = "the RoI volume outside the excluded set";
  j["epsilon"] = r.epsilon;
  nlohmann::json ex;
  std::string def;
  nlohmann::json names = nlohmann::json::array();
  for (int i : r.equilibrium_states) {
    const std::string& s = r.state_names[static_cast<std::size_t>(i)];
    names.push_back(s);
    def += (def.empty() ? "" : " and ") + ("|" + s + "| < epsilon");
  }
  ex["states"] = names;
  ex["definition"] = def;
  ex["roi_fraction"] = r.excluded_volume;
  j["excluded_set"] = ex;
  j["roi"] = BoxJson(r, r.roi_lo, r.roi_hi);
  j["boxes"] = r.leaves;
  j["boxes_evaluated"] = r.boxes_evaluated;
  j["wall_time_s"] = r.wall_time_s;
  j["boxes_per_s"] = r.wall_time_s > 0 ? static_cast<double>(r.boxes_evaluated) / r.wall_time_s : 0.0;
  j["depth_reached"] = r.depth_reached;
  j["time_limit_reached"] = r.time_limit_reached;
  j["nonsafe_regions"] = r.regions;
  j["largest_nonsafe_region"] = RegionJson(r, r.largest);
  j["nonsafe"] = RegionJson(r, r.nonsafe);
  j["violating"] = RegionJson(r, r.violating);
  return j;
}

std::string BoxesCsv(const std::vector<std::pair<std::string, const CertifyResult*>>& axes) {
  std::vector<std::string> states;
  std::map<std::string, std::size_t> column;
  for (const auto& [label, r] : axes)
    for (const std::string& s : r->state_names)
      if (column.emplace(s, states.size()).second) states.push_back(s);
  std::ostringstream os;
  os << "axis,status";
  for (const std::string& s : states) os << "," << s << "_lo," << s << "_hi";
  os << "\n";
  std::vector<std::string> cells(2 * states.size());
  for (const auto& [label, r] : axes) {
    const int n = r->dim();
    std::vector<std::size_t> col(static_cast<std::size_t>(n));
    for (int d = 0; d < n; ++d) col[static_cast<std::size_t>(d)] = column.at(r->state_names[static_cast<std::size_t>(d)]);
    for (std::size_t i = 0; i < r->nodes.size(); ++i) {
      const CertifyNode& nd = r->nodes[i];
      if (nd.child >= 0 || nd.status == BoxStatus::kExcluded) continue;
      std::fill(cells.begin(), cells.end(), std::string());
      for (int d = 0; d < n; ++d) {
        cells[2 * col[static_cast<std::size_t>(d)]] = FormatDouble(r->lo(static_cast<int>(i))[d]);
        cells[2 * col[static_cast<std::size_t>(d)] + 1] = FormatDouble(r->hi(static_cast<int>(i))[d]);
      }
      os << label << "," << BoxStatusName(nd.status);
      for (const std::string& c : cells) os << "," << c;
      os << "\n";
    }
  }
  return os.str();
}

std::vector<SectionRect> Section(const CertifyResult& r, int dim_x, int dim_y, const Eigen::VectorXd& at) {
  std::vector<SectionRect> out;
  std::vector<int> stack(r.roots.rbegin(), r.roots.rend());
  while (!stack.empty()) {
    const int node = stack.back();
    stack.pop_back();
    bool cut = true;
    for (int d = 0; d < r.dim() && cut; ++d)
      if (d != dim_x && d != dim_y) cut = r.lo(node)[d] <= at(d) && at(d) <= r.hi(node)[d];
    if (!cut) continue;
    const CertifyNode& nd = r.nodes[static_cast<std::size_t>(node)];
    if (nd.child >= 0) {
      stack.push_back(nd.child + 1);
      stack.push_back(nd.child);
      continue;
    }
    out.push_back({nd.status, r.lo(node)[dim_x], r.hi(node)[dim_x], r.lo(node)[dim_y], r.hi(node)[dim_y]});
  }
  return out;
}

}  // namespace isim::policy::method
