// The campaign summary (summary.json) computed from runs.csv.
#include "campaign_summary.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "isim/base/atomic_file.hpp"
#include "isim/campaign/statistics.hpp"
#include "runs_csv.hpp"

namespace isim::campaign {

namespace fs = std::filesystem;

CampaignSummary WriteCampaignSummary(const std::string& out_dir, const Scenario& base, const CampaignSpec& c,
                                     double radii) {
  const RunsTable t = ReadRunsCsv((fs::path(out_dir) / "runs.csv").string());
  const std::size_t c_ih = t.Column("impact_h_m"), c_iv = t.Column("impact_v_m");
  std::vector<double> radial;
  const std::size_t c_term = t.Column("termination"), c_hit = t.Column("hit"), c_miss = t.Column("miss_distance_m"),
                    c_ttc = t.Column("time_to_closest_s"), c_spd = t.Column("speed_at_closest_mps"),
                    c_cell = t.Column("cell");
  CampaignSummary sum;
  std::vector<double> miss, ttc, spd;
  std::map<std::string, int> reasons;
  std::map<int, std::pair<int, int>> cell_hits;  // cell -> (runs, hits)
  for (const auto& f : t.rows) {
    ++sum.runs;
    const bool hit = f[c_hit] == "1";
    sum.hits += hit;
    ++reasons[f[c_term]];
    auto& ch = cell_hits[std::stoi(f[c_cell])];
    ++ch.first;
    ch.second += hit;
    if (!f[c_miss].empty()) miss.push_back(std::stod(f[c_miss]));
    if (!f[c_ih].empty() && !f[c_iv].empty()) radial.push_back(std::hypot(std::stod(f[c_ih]), std::stod(f[c_iv])));
    if (!f[c_ttc].empty()) ttc.push_back(std::stod(f[c_ttc]));
    if (!f[c_spd].empty()) spd.push_back(std::stod(f[c_spd]));
  }
  sum.success_rate = sum.runs ? static_cast<double>(sum.hits) / sum.runs : 0.0;
  WilsonInterval(sum.hits, sum.runs, &sum.ci95_lo, &sum.ci95_hi);
  nlohmann::json j;
  j["scenario"] = base.name;
  j["scenario_file"] = std::filesystem::absolute(base.source_path).lexically_normal().string();
  j["seed"] = c.seed;
  j["runs"] = sum.runs;
  j["hits"] = sum.hits;
  j["success_rate"] = sum.success_rate;
  j["success_rate_ci95"] = {sum.ci95_lo, sum.ci95_hi};
  auto stats = [](const std::vector<double>& v) {
    nlohmann::json s;
    double mean = 0;
    for (double x : v) mean += x;
    s["mean"] = v.empty() ? nlohmann::json(nullptr) : nlohmann::json(mean / v.size());
    s["median"] = v.empty() ? nlohmann::json(nullptr) : nlohmann::json(Quantile(v, 0.5));
    s["p95"] = v.empty() ? nlohmann::json(nullptr) : nlohmann::json(Quantile(v, 0.95));
    s["max"] = v.empty() ? nlohmann::json(nullptr) : nlohmann::json(*std::max_element(v.begin(), v.end()));
    return s;
  };
  j["miss_distance_m"] = stats(miss);
  // CEP: median radial miss of the impact points in the target plane.
  j["cep_m"] = radial.empty() ? nlohmann::json(nullptr) : nlohmann::json(Quantile(radial, 0.5));
  j["hit_radius_m"] = radii;
  j["time_to_closest_s"] = stats(ttc);
  j["speed_at_closest_mps"] = stats(spd);
  j["terminations"] = reasons;
  if (c.cells() > 1) {
    nlohmann::json cells = nlohmann::json::array();
    for (const auto& [cell, rh] : cell_hits) {
      nlohmann::json e;
      e["cell"] = cell;
      e["runs"] = rh.first;
      e["hits"] = rh.second;
      e["success_rate"] = static_cast<double>(rh.second) / rh.first;
      const RunSpec spec = PlanRun(c, cell * c.runs);
      for (std::size_t i = 0; i < c.vary.size(); ++i)
        if (c.vary[i].kind == "grid") e[c.vary[i].path] = spec.values[i];
      cells.push_back(e);
    }
    j["cells"] = cells;
  }
  WriteFileAtomic((fs::path(out_dir) / "summary.json").string(), j.dump(2) + "\n");
  return sum;
}

}  // namespace isim::campaign
