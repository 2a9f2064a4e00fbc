// The campaign section of a scenario: reading and validating the distributions, the plan of
// each run from (seed, run index) alone, and the scenario of one run.
#include "isim/scenarios/campaign_spec.hpp"

#include <optional>
#include <random>
#include <regex>
#include <sstream>

#include "isim/base/yaml_archive.hpp"
#include "isim/base/errors.hpp"
#include "isim/base/format.hpp"
#include "isim/base/random.hpp"

namespace isim::scenarios {

namespace {

const auto Num = ExactNumber;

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

YAML::Node ResolvedNode(const Scenario& base) { return YAML::Load(ResolvedScenarioYaml(base)); }

}  // namespace

int CampaignSpec::cells() const {
  int n = 1;
  for (const auto& d : vary)
    if (d.kind == "grid") n *= static_cast<int>(d.values.size());
  return n;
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
  r.seed = SplitMix64Mix(c.seed ^ SplitMix64Mix(static_cast<std::uint64_t>(index) + 1));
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

}  // namespace isim::scenarios
