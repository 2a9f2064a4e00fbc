#include "isim/scenarios/campaign.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <optional>
#include <random>
#include <regex>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "isim/scenarios/intercept.hpp"
#include "isim/scenarios/output.hpp"
#include "isim/scenarios/yaml_archive.hpp"
#include "isim/sim/errors.hpp"

namespace isim::scenarios {

namespace fs = std::filesystem;

namespace {

std::uint64_t SplitMix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

struct Segment {
  std::string key;
  int index = -1;
};

std::vector<Segment> ParsePath(const std::string& path) {
  static const std::regex seg(R"(^([A-Za-z0-9_]+)(\[(\d+)\])?$)");
  std::vector<Segment> out;
  std::stringstream ss(path);
  std::string part;
  while (std::getline(ss, part, '.')) {
    std::smatch m;
    if (!std::regex_match(part, m, seg)) return {};
    out.push_back({m[1].str(), m[3].matched ? std::stoi(m[3].str()) : -1});
  }
  return out;
}

// The node at `path` inside `root` (rebinding, so assignments modify the tree), or an invalid
// node when the path does not exist.
std::optional<YAML::Node> Find(YAML::Node root, const std::string& path) {
  const auto segs = ParsePath(path);
  if (segs.empty()) return std::nullopt;
  YAML::Node cur;
  cur.reset(root);
  for (const auto& s : segs) {
    if (!cur.IsMap() || !cur[s.key]) return std::nullopt;
    YAML::Node next = cur[s.key];
    cur.reset(next);
    if (s.index >= 0) {
      if (!cur.IsSequence() || s.index >= static_cast<int>(cur.size())) return std::nullopt;
      YAML::Node el = cur[s.index];
      cur.reset(el);
    }
  }
  return cur;
}

std::string Num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

YAML::Node ResolvedNode(const Scenario& base) { return YAML::Load(ResolvedScenarioYaml(base)); }

std::string CsvQuote(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += "\"\"";
    else if (c == '\n' || c == '\r') out += ' ';
    else out += c;
  }
  return out + "\"";
}

std::vector<std::string> CsvSplit(const std::string& line) {
  std::vector<std::string> f;
  std::string cur;
  bool q = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (q) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') cur += '"', ++i;
      else if (c == '"') q = false;
      else cur += c;
    } else if (c == '"') {
      q = true;
    } else if (c == ',') {
      f.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  f.push_back(cur);
  return f;
}

std::string CsvHeader(const CampaignSpec& c) {
  std::string h = "run,cell,seed,termination,hit,miss_distance_m,miss_minus_radii_m,"
                  "time_to_closest_s,speed_at_closest_mps,t_end_s,max_tilt_deg";
  for (const auto& d : c.vary) h += "," + d.path;
  return h + ",message\n";
}

std::string CsvRow(const RunRecord& r, double radii) {
  std::string row = std::to_string(r.spec.index) + "," + std::to_string(r.spec.cell) + "," +
                    std::to_string(r.spec.seed) + "," + r.termination + "," +
                    (r.intercept.hit ? "1" : "0") + ",";
  const bool m = r.intercept.measured;
  row += (m ? Num(r.intercept.miss_distance_m) : "") + ",";
  row += (m ? Num(r.intercept.miss_distance_m - radii) : "") + ",";
  row += (m ? Num(r.intercept.time_to_closest_s) : "") + ",";
  row += (m ? Num(r.intercept.speed_at_closest_mps) : "") + ",";
  row += Num(r.t_end_s) + "," + Num(r.max_tilt_deg);
  for (double v : r.spec.values) row += "," + Num(v);
  return row + "," + CsvQuote(r.message) + "\n";
}

double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const double pos = q * (v.size() - 1);
  const std::size_t i = static_cast<std::size_t>(std::floor(pos));
  const double f = pos - i;
  return i + 1 < v.size() ? v[i] * (1 - f) + v[i + 1] * f : v[i];
}

}  // namespace

int CampaignSpec::cells() const {
  int n = 1;
  for (const auto& d : vary)
    if (d.kind == "grid") n *= static_cast<int>(d.values.size());
  return n;
}

void WilsonInterval(int k, int n, double* lo, double* hi) {
  if (n == 0) {
    *lo = 0;
    *hi = 1;
    return;
  }
  const double z = 1.959963984540054, p = static_cast<double>(k) / n;
  const double den = 1 + z * z / n;
  const double centre = (p + z * z / (2.0 * n)) / den;
  const double half = z * std::sqrt(p * (1 - p) / n + z * z / (4.0 * n * n)) / den;
  *lo = std::max(0.0, centre - half);
  *hi = std::min(1.0, centre + half);
}

CampaignSpec LoadCampaign(const YAML::Node& root, const std::string& path, const Scenario& base) {
  CampaignSpec c;
  const YAML::Node n = root["campaign"];
  if (!n) return c;
  if (!n.IsMap()) throw InputError(Where(path, n) + ": key 'campaign': expected a mapping");
  const YAML::Node resolved = ResolvedNode(base);
  for (const auto& kv : n) {
    const std::string k = kv.first.Scalar();
    const std::string key = "campaign." + k;
    auto fail = [&](const YAML::Node& at, const std::string& msg) {
      throw InputError(Where(path, at) + ": key '" + key + "': " + msg);
    };
    if (k == "runs") {
      long long v = 0;
      try {
        v = kv.second.as<long long>();
      } catch (const YAML::Exception&) {
        fail(kv.second, "expected a whole number");
      }
      if (v < 1 || v > 10000000) fail(kv.second, "must be in [1, 10000000]");
      c.runs = static_cast<int>(v);
    } else if (k == "seed") {
      try {
        c.seed = kv.second.as<std::uint64_t>();
      } catch (const YAML::Exception&) {
        fail(kv.second, "expected a non-negative whole number");
      }
    } else if (k == "vary") {
      if (!kv.second.IsMap()) fail(kv.second, "expected a mapping of field paths to distributions");
      for (const auto& v : kv.second) {
        Distribution d;
        d.path = v.first.Scalar();
        const std::string vkey = "campaign.vary." + d.path;
        auto vfail = [&](const YAML::Node& at, const std::string& msg) {
          throw InputError(Where(path, at) + ": key '" + vkey + "': " + msg);
        };
        const auto target = Find(resolved, d.path);
        if (!target) vfail(v.first, "no such field in the scenario (paths look like target.position_ned_m[1])");
        if (!target->IsScalar()) vfail(v.first, "not a single number (index a sequence element with [i])");
        try {
          (void)target->as<double>();
        } catch (const YAML::Exception&) {
          vfail(v.first, "not a numeric field");
        }
        if (!v.second.IsMap() || v.second.size() != 1)
          vfail(v.second, "expected one of {uniform: [lo, hi]}, {normal: [mean, sd]}, {choice: [...]}, {grid: [...]}");
        const auto dist = *v.second.begin();
        d.kind = dist.first.Scalar();
        if (d.kind != "uniform" && d.kind != "normal" && d.kind != "choice" && d.kind != "grid")
          vfail(dist.first, "unknown distribution '" + d.kind + "' (uniform, normal, choice, grid)");
        if (!dist.second.IsSequence()) vfail(dist.second, "expected a list of numbers");
        for (const auto& e : dist.second) {
          double x = 0;
          try {
            x = e.as<double>();
          } catch (const YAML::Exception&) {
            vfail(e, "expected a number");
          }
          if (!std::isfinite(x)) vfail(e, "values must be finite");
          d.values.push_back(x);
        }
        if ((d.kind == "uniform" || d.kind == "normal") && d.values.size() != 2)
          vfail(dist.second, d.kind + " takes exactly two numbers");
        if (d.kind == "uniform" && d.values[0] > d.values[1])
          vfail(dist.second, "uniform low " + Num(d.values[0]) + " is above high " + Num(d.values[1]));
        if (d.kind == "normal" && d.values[1] < 0) vfail(dist.second, "normal sd must be >= 0");
        if (d.values.empty()) vfail(dist.second, "needs at least one value");
        c.vary.push_back(d);
      }
    } else {
      fail(kv.first, "unknown key (known keys here: runs, seed, vary)");
    }
  }
  if (static_cast<long long>(c.runs) * c.cells() > 10000000)
    throw InputError(path + ": key 'campaign': more than 10^7 runs");
  return c;
}

RunSpec PlanRun(const CampaignSpec& c, int index) {
  RunSpec r;
  r.index = index;
  r.cell = index / c.runs;
  r.seed = SplitMix64(c.seed ^ SplitMix64(static_cast<std::uint64_t>(index) + 1));
  std::mt19937_64 rng(r.seed);
  // Grid coordinates of the cell, first grid varying slowest.
  int rem = r.cell, stride = c.cells();
  for (const auto& d : c.vary) {
    double v = 0;
    if (d.kind == "uniform") {
      v = std::uniform_real_distribution<double>(d.values[0], d.values[1])(rng);
    } else if (d.kind == "normal") {
      v = d.values[1] > 0 ? std::normal_distribution<double>(d.values[0], d.values[1])(rng) : d.values[0];
    } else if (d.kind == "choice") {
      v = d.values[std::uniform_int_distribution<std::size_t>(0, d.values.size() - 1)(rng)];
    } else {
      stride /= static_cast<int>(d.values.size());
      v = d.values[rem / stride];
      rem %= stride;
    }
    r.values.push_back(v);
  }
  return r;
}

Scenario ScenarioForRun(const Scenario& base, const CampaignSpec& c, const RunSpec& r) {
  if (c.vary.empty()) return base;
  YAML::Node root = ResolvedNode(base);
  for (std::size_t i = 0; i < c.vary.size(); ++i) {
    auto n = Find(root, c.vary[i].path);
    ISIM_CHECK(n.has_value(), "campaign path vanished: " + c.vary[i].path);
    const double v = r.values[i];
    // Exact text; an integer field given a fractional value is rejected by the reader.
    *n = YAML::Node(Num(v));
  }
  try {
    return LoadScenarioFromNode(root, base.source_path);
  } catch (const InputError& e) {
    throw InputError("run " + std::to_string(r.index) + ": sampled values make the scenario invalid: " + e.what());
  }
}

RunRecord FlyRun(const Scenario& base, const CampaignSpec& c, const RunSpec& spec) {
  RunRecord rec;
  rec.spec = spec;
  try {
    const Scenario s = ScenarioForRun(base, c, spec);
    const sim::RunResult r = FlyScenario(s, nullptr, &rec.intercept, spec.seed);
    rec.termination = r.termination;
    rec.message = r.message;
    rec.t_end_s = r.t_end_s;
    rec.max_tilt_deg = r.max_tilt_rad * 180.0 / M_PI;
  } catch (const std::exception& e) {
    // One run's failure is recorded; the campaign goes on.
    rec.termination = "run_error";
    rec.message = e.what();
  }
  return rec;
}

CampaignSummary RunBatch(const BatchOptions& o) {
  // 1. Load and validate everything before anything is written.
  const YAML::Node root = LoadYamlNode(o.scenario_path);
  const Scenario base = LoadScenarioFromNode(root, o.scenario_path);
  CampaignSpec c = LoadCampaign(root, o.scenario_path, base);
  if (o.runs_override > 0) c.runs = o.runs_override;
  const int total = c.total_runs();
  {
    const Scenario first = ScenarioForRun(base, c, PlanRun(c, 0));
    if (first.policy.type != "none") (void)MakePolicy(first);  // bad policy files fail here
  }
  const std::string csv_path = (fs::path(o.out_dir) / "runs.csv").string();
  const std::string header = CsvHeader(c);
  std::vector<char> done(total, 0);
  std::string kept;  // complete rows of a previous, interrupted campaign
  if (fs::exists(csv_path)) {
    if (!o.resume)
      throw InputError(csv_path + ": exists; pass --resume to continue that campaign, or choose another --out");
    std::ifstream in(csv_path, std::ios::binary);
    std::string line;
    if (!std::getline(in, line) || line + "\n" != header)
      throw InputError(csv_path + ": its columns differ from this scenario's; cannot resume");
    kept = header;
    while (std::getline(in, line)) {
      if (in.eof()) break;  // no newline: a row cut by the interruption, redone
      const auto f = CsvSplit(line);
      int idx = -1;
      try {
        idx = std::stoi(f.at(0));
      } catch (...) {
        break;
      }
      if (idx < 0 || idx >= total) break;
      done[idx] = 1;
      kept += line + "\n";
    }
  }
  EnsureDirectory(o.out_dir);
  {
    std::string resolved = ResolvedScenarioYaml(base);
    YAML::Node camp;
    camp["runs"] = c.runs;
    camp["seed"] = c.seed;
    for (const auto& d : c.vary) camp["vary"][d.path][d.kind] = d.values;
    YAML::Node wrap;
    wrap["campaign"] = camp;
    WriteFileAtomic((fs::path(o.out_dir) / "scenario.resolved.yaml").string(), resolved + EmitYaml(wrap));
  }
  // Rewrite the kept prefix whole (drops a cut last row), then append as runs finish.
  WriteFileAtomic(csv_path, kept.empty() ? header : kept);
  std::ofstream csv(csv_path, std::ios::binary | std::ios::app);
  if (!csv) throw std::runtime_error(csv_path + ": cannot open for appending");

  std::vector<int> pending;
  for (int i = 0; i < total; ++i)
    if (!done[i]) pending.push_back(i);
  const double radii = base.target.radius_m + base.vehicle.params.collision_radius_m;
  const int jobs = std::max(1, o.jobs > 0 ? o.jobs : static_cast<int>(std::thread::hardware_concurrency()));
  std::vector<std::optional<RunRecord>> results(pending.size());
  std::mutex mu;
  std::condition_variable cv;
  std::atomic<std::size_t> next{0};
  std::vector<std::thread> workers;
  for (int w = 0; w < std::min<int>(jobs, std::max<std::size_t>(1, pending.size())); ++w)
    workers.emplace_back([&]() {
      for (;;) {
        const std::size_t k = next.fetch_add(1);
        if (k >= pending.size()) return;
        RunRecord r = FlyRun(base, c, PlanRun(c, pending[k]));
        {
          std::lock_guard<std::mutex> lock(mu);
          results[k] = std::move(r);
        }
        cv.notify_one();
      }
    });
  // Write rows in run order as soon as the next one is finished.
  const auto t0 = std::chrono::steady_clock::now();
  const bool tty = isatty(STDERR_FILENO);
  for (std::size_t k = 0; k < pending.size(); ++k) {
    RunRecord r;
    {
      std::unique_lock<std::mutex> lock(mu);
      cv.wait(lock, [&] { return results[k].has_value(); });
      r = std::move(*results[k]);
      results[k].reset();
    }
    csv << CsvRow(r, radii);
    csv.flush();
    if (o.progress && (tty || (k + 1) % std::max<std::size_t>(1, pending.size() / 10) == 0 || k + 1 == pending.size())) {
      const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const double rate = (k + 1) / std::max(el, 1e-9);
      const double eta = (pending.size() - k - 1) / rate;
      char line[160];
      std::snprintf(line, sizeof line, "batch: %d/%d runs, %.1f runs/s, ETA %.0f s", total - static_cast<int>(pending.size() - k - 1),
                    total, rate, eta);
      std::cerr << (tty ? "\r" : "") << line << (tty && k + 1 < pending.size() ? "" : "\n") << std::flush;
    }
  }
  for (auto& t : workers) t.join();
  csv.close();
  if (!csv) throw std::runtime_error(csv_path + ": write failed");

  // 2. The summary, from runs.csv itself (also the rows of a resumed campaign).
  std::ifstream in(csv_path);
  std::string line;
  std::getline(in, line);
  const auto cols = CsvSplit(line);
  auto col = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(cols.begin(), cols.end(), name) - cols.begin());
  };
  const std::size_t c_term = col("termination"), c_hit = col("hit"), c_miss = col("miss_distance_m"),
                    c_ttc = col("time_to_closest_s"), c_spd = col("speed_at_closest_mps"), c_cell = col("cell");
  CampaignSummary sum;
  std::vector<double> miss, ttc, spd;
  std::map<std::string, int> reasons;
  std::map<int, std::pair<int, int>> cell_hits;  // cell -> (runs, hits)
  while (std::getline(in, line)) {
    const auto f = CsvSplit(line);
    ++sum.runs;
    const bool hit = f[c_hit] == "1";
    sum.hits += hit;
    ++reasons[f[c_term]];
    auto& ch = cell_hits[std::stoi(f[c_cell])];
    ++ch.first;
    ch.second += hit;
    if (!f[c_miss].empty()) miss.push_back(std::stod(f[c_miss]));
    if (!f[c_ttc].empty()) ttc.push_back(std::stod(f[c_ttc]));
    if (!f[c_spd].empty()) spd.push_back(std::stod(f[c_spd]));
  }
  sum.success_rate = sum.runs ? static_cast<double>(sum.hits) / sum.runs : 0.0;
  WilsonInterval(sum.hits, sum.runs, &sum.ci95_lo, &sum.ci95_hi);
  nlohmann::json j;
  j["scenario"] = base.name;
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
  // For a straight pass the closest-approach offset lies in the target plane (normal to the
  // approach), so the radial miss there is the miss distance.
  j["cep_m"] = miss.empty() ? nlohmann::json(nullptr) : nlohmann::json(Quantile(miss, 0.5));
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
  WriteFileAtomic((fs::path(o.out_dir) / "summary.json").string(), j.dump(2) + "\n");
  return sum;
}

}  // namespace isim::scenarios
