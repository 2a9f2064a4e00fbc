// The campaign summary (summary.json) computed from runs.csv.
#include "campaign_summary.hpp"

#include <algorithm>
#include <array>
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

namespace {
constexpr std::size_t kListedRunErrors = 100;  // run errors listed one by one in summary.json
}  // namespace

CampaignSummary WriteCampaignSummary(const std::string& out_dir, const Scenario& base, const CampaignSpec& c,
                                     double radii) {
  const RunsTable t = ReadRunsCsv((fs::path(out_dir) / "runs.csv").string());
  const std::size_t c_ih = t.Column("impact_h_m"), c_iv = t.Column("impact_v_m");
  std::vector<double> radial;
  const std::size_t c_term = t.Column("termination"), c_hit = t.Column("hit"), c_miss = t.Column("miss_distance_m"),
                    c_ttc = t.Column("time_to_closest_s"), c_spd = t.Column("speed_at_closest_mps"),
                    c_run = t.Column("run"), c_msg = t.Column("message"),
                    c_drop = t.Column("detection_dropouts");
  CampaignSummary sum;
  std::vector<double> miss, ttc, spd, dropouts;
  std::map<std::string, int> reasons;
  std::map<int, std::array<int, 3>> cell_hits;  // cell -> (runs, valid runs, hits)
  nlohmann::json error_list = nlohmann::json::array();
  for (const auto& f : t.rows) {
    ++sum.runs;
    ++reasons[f[c_term]];
    // The run's grid cell from its index, as PlanRun gives it, not from the cell column: a row
    // kept by --resume may hold any number there, and PlanRun(c, cell * c.runs) below indexes
    // the grids with it (a cell past the last read beyond the grid's values).
    auto& ch = cell_hits[std::stoi(f[c_run]) / c.runs];
    ++ch[0];
    // A name runs.csv holds that is no reason is not a run error (runs.csv is checked on resume).
    const auto reason = sim::ParseTerminationReason(f[c_term]);
    if (reason && sim::IsRunError(*reason)) {
      if (++sum.run_errors == 1) sum.first_run_error = "run " + f[c_run] + ": " + f[c_term] + ": " + f[c_msg];
      if (error_list.size() < kListedRunErrors)
        error_list.push_back({{"run", std::stoi(f[c_run])}, {"termination", f[c_term]}, {"message", f[c_msg]}});
      continue;  // no outcome to count
    }
    ++sum.valid_runs;
    ++ch[1];
    const bool hit = f[c_hit] == "1";
    sum.hits += hit;
    ch[2] += hit;
    if (!f[c_miss].empty()) miss.push_back(std::stod(f[c_miss]));
    if (!f[c_ih].empty() && !f[c_iv].empty()) radial.push_back(std::hypot(std::stod(f[c_ih]), std::stod(f[c_iv])));
    if (!f[c_ttc].empty()) ttc.push_back(std::stod(f[c_ttc]));
    if (!f[c_spd].empty()) spd.push_back(std::stod(f[c_spd]));
    if (!f[c_drop].empty()) dropouts.push_back(std::stod(f[c_drop]));
  }
  sum.success_rate = sum.valid_runs ? static_cast<double>(sum.hits) / sum.valid_runs : 0.0;
  WilsonInterval(sum.hits, sum.valid_runs, &sum.ci95_lo, &sum.ci95_hi);
  nlohmann::json j;
  j["scenario"] = base.name;
  j["scenario_file"] = std::filesystem::absolute(base.source_path).lexically_normal().string();
  j["seed"] = c.seed;
  j["runs"] = sum.runs;
  j["valid_runs"] = sum.valid_runs;
  j["run_errors"] = sum.run_errors;
  j["run_error_list"] = error_list;  // the first kListedRunErrors, in run order
  j["run_error_list_complete"] = static_cast<int>(error_list.size()) == sum.run_errors;
  j["hits"] = sum.hits;
  // Over valid runs; null when there is none.
  j["success_rate"] = sum.valid_runs ? nlohmann::json(sum.success_rate) : nlohmann::json(nullptr);
  j["success_rate_ci95"] = sum.valid_runs ? nlohmann::json({sum.ci95_lo, sum.ci95_hi}) : nlohmann::json(nullptr);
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
  j["detection_dropouts"] = stats(dropouts);  // frames without a detection, per valid run
  j["terminations"] = reasons;
  if (c.cells() > 1) {
    nlohmann::json cells = nlohmann::json::array();
    for (const auto& [cell, rh] : cell_hits) {
      nlohmann::json e;
      e["cell"] = cell;
      e["runs"] = rh[0];
      e["valid_runs"] = rh[1];
      e["hits"] = rh[2];
      e["success_rate"] = rh[1] ? nlohmann::json(static_cast<double>(rh[2]) / rh[1]) : nlohmann::json(nullptr);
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
