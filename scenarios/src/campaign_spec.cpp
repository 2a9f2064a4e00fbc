// The campaign section of a scenario: reading and validating the distributions, the plan of
// each run from (seed, run index) alone, and the scenario of one run.
#include "isim/scenarios/campaign_spec.hpp"

#include <cmath>
#include <limits>
#include <optional>
#include <type_traits>
#include <random>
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

// Segments "key" or "key[i]" (key: [A-Za-z0-9_]+, i: decimal digits) joined by '.'; empty if the
// path has another form. Parsed by hand: std::regex recursed once per character (a key of ~25k
// characters overflowed the stack), and std::stoi threw std::out_of_range for a long index.
std::vector<Segment> ParsePath(const std::string& path) {
  auto is_key_char = [](char ch) {
    return (ch >= 'A' && ch <= 'Z') || (ch >= 'a' && ch <= 'z') || (ch >= '0' && ch <= '9') || ch == '_';
  };
  std::vector<Segment> out;
  std::stringstream ss(path);
  std::string part;
  while (std::getline(ss, part, '.')) {
    std::size_t i = 0;
    while (i < part.size() && is_key_char(part[i])) ++i;
    if (i == 0) return {};
    Segment s{part.substr(0, i), -1};
    if (i < part.size()) {
      if (part[i] != '[' || part.back() != ']' || i + 2 >= part.size()) return {};
      long long index = 0;
      for (std::size_t k = i + 1; k + 1 < part.size(); ++k) {
        if (part[k] < '0' || part[k] > '9') return {};
        index = index * 10 + (part[k] - '0');
        if (index > std::numeric_limits<int>::max()) return {};  // no sequence is that long
      }
      s.index = static_cast<int>(index);
    }
    out.push_back(s);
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

// An archive that sets the numeric field at one path of a config struct, with the readers'
// checks (Bounds, whole numbers for integer fields): a run's sampled value goes straight into
// its scenario, with no YAML text in between (the same double a YAML round trip of its exact
// text gives).
class PathSetter {
 public:
  PathSetter(const std::vector<Segment>& segs, std::size_t depth, double value, const std::string& where)
      : segs_(segs), depth_(depth), value_(value), where_(where) {}
  bool found() const { return found_; }

  template <class T>
  void Visit(const char* name, T* v, const Bounds& b = Bounds::Any()) {
    if (found_ || depth_ >= segs_.size() || segs_[depth_].key != name) return;
    Apply(v, b, segs_[depth_].index);
  }
  void VisitChoice(const char*, std::string*, const std::vector<std::string>&) {}
  void Ignore(const char*) {}

  // The field at `segs[depth...]` of struct `v`.
  template <class T>
  bool Into(T* v) {
    v->Serialize(this);
    return found_;
  }

 private:
  bool Last() const { return depth_ + 1 == segs_.size(); }
  [[noreturn]] void Fail(const std::string& msg) const {
    std::string key;
    for (const auto& s : segs_) key += (key.empty() ? "" : ".") + s.key + (s.index >= 0 ? "[" + std::to_string(s.index) + "]" : "");
    throw InputError(where_ + ": key '" + key + "': " + msg);
  }
  void CheckBounds(const Bounds& b) const {
    if (const std::string why = b.Violation(value_); !why.empty()) Fail(why);
  }
  template <class I>
  void SetInteger(I* v, const Bounds& b) {
    if (!(value_ == std::floor(value_)) || std::abs(value_) > 9.0e15 || (std::is_unsigned_v<I> && value_ < 0))
      Fail("expected an integer, got '" + ExactNumber(value_) + "'");
    if (value_ < static_cast<double>(std::numeric_limits<I>::lowest()) ||
        value_ > static_cast<double>(std::numeric_limits<I>::max()))
      Fail("value " + ExactNumber(value_) + " does not fit the field");
    CheckBounds(b);
    *v = static_cast<I>(value_);
    found_ = true;
  }
  void Leaf(double* v, const Bounds& b) {
    CheckBounds(b);
    *v = value_;
    found_ = true;
  }
  void Leaf(int* v, const Bounds& b) { SetInteger(v, b); }
  void Leaf(long long* v, const Bounds& b) { SetInteger(v, b); }
  void Leaf(unsigned long long* v, const Bounds& b) { SetInteger(v, b); }
  template <class T>
  void Leaf(T*, const Bounds&) {}  // not a number: not found
  // A struct: the rest of the path inside it.
  template <class T, class = void>
  struct HasSerialize : std::false_type {};
  template <class T>
  struct HasSerialize<T, std::void_t<decltype(std::declval<T&>().Serialize(static_cast<PathSetter*>(nullptr)))>>
      : std::true_type {};
  template <class T>
  void Descend(T* v) {
    if constexpr (HasSerialize<T>::value) {
      PathSetter inner(segs_, depth_ + 1, value_, where_);
      found_ = inner.Into(v);
    }
  }
  template <class T>
  void Apply(T* v, const Bounds& b, int index) {
    if (index >= 0) {
      if constexpr (std::is_same_v<T, Eigen::Vector3d>) {
        if (Last() && index < 3) {
          double x = (*v)[index];
          Leaf(&x, b);
          (*v)[index] = x;
        }
      } else if constexpr (IsVector<T>::value) {
        if (index >= static_cast<int>(v->size())) return;
        auto& e = (*v)[static_cast<std::size_t>(index)];
        using E = std::decay_t<decltype(e)>;
        if (Last()) {
          if constexpr (std::is_arithmetic_v<E>) Leaf(&e, b);
        } else {
          Descend(&e);
        }
      }
      return;
    }
    if (Last()) Leaf(v, b);
    else if constexpr (std::is_class_v<T> && !std::is_same_v<T, std::string> && !std::is_same_v<T, Eigen::Vector3d> &&
                       !IsVector<T>::value)
      Descend(v);
  }
  template <class T>
  struct IsVector : std::false_type {};
  template <class E>
  struct IsVector<std::vector<E>> : std::true_type {};

  const std::vector<Segment>& segs_;
  std::size_t depth_;
  double value_;
  const std::string& where_;
  bool found_ = false;
};

// Sets `path` of the scenario `s` (the resolved scenario's layout: vehicle inline, the
// policy's params under policy.params) to `value`; false if there is no such numeric field.
bool SetField(Scenario* s, const std::string& path, double value) {
  const auto segs = ParsePath(path);
  if (segs.empty()) return false;
  PathSetter top(segs, 0, value, s->source_path);
  if (segs[0].key == "vehicle" && segs[0].index < 0) {
    PathSetter in(segs, 1, value, s->source_path);
    return segs.size() > 1 && in.Into(&s->vehicle);
  }
  if (segs.size() > 2 && segs[0].key == "policy" && segs[1].key == "params" && segs[0].index < 0 && segs[1].index < 0) {
    PathSetter in(segs, 2, value, s->source_path);
    return policy::VisitPolicyParams(&s->policy.params, false, [&](auto* p) { return in.Into(p); });
  }
  return top.Into(s);
}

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
        double current = 0;
        try {
          current = target->as<double>();
        } catch (const YAML::Exception&) {
          vfail(v.first, "not a numeric field");
        }
        // Each run sets the field directly (ScenarioForRun): it must be reachable so.
        Scenario probe = base;
        if (!SetField(&probe, d.path, current)) vfail(v.first, "not a numeric field a campaign can vary");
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
        // Checked per grid: the product of the grid sizes (cells(), an int) must not overflow.
        if (d.kind == "grid" && static_cast<long long>(c.cells()) * static_cast<long long>(d.values.size()) > 10000000)
          vfail(dist.second, "the grids make more than 10^7 cells");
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
      v = UniformReal(&rng, d.values[0], d.values[1]);
    } else if (d.kind == "normal") {
      v = d.values[1] > 0 ? Normal(&rng, d.values[0], d.values[1]) : d.values[0];
    } else if (d.kind == "choice") {
      v = d.values[UniformIndex(&rng, d.values.size())];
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
  Scenario s = base;
  try {
    for (std::size_t i = 0; i < c.vary.size(); ++i)
      ISIM_CHECK(SetField(&s, c.vary[i].path, r.values[i]), "campaign path vanished: " + c.vary[i].path);
    ValidateScenario(s);
  } catch (const InputError& e) {
    throw InputError("run " + std::to_string(r.index) + ": sampled values make the scenario invalid: " + e.what());
  }
  return s;
}

}  // namespace isim::scenarios
