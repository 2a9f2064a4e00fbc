#include "batch_files.hpp"

#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>

#include "crash_journal.hpp"
#include "isim/base/atomic_file.hpp"
#include "isim/base/errors.hpp"
#include "isim/base/yaml_archive.hpp"
#include "isim/flight/make_policy.hpp"
#include "isim/scenarios/scenario_file.hpp"
#include "runs_csv.hpp"

namespace isim::campaign {

namespace fs = std::filesystem;

namespace {

// DIR/scenario.resolved.yaml of a campaign: the resolved base scenario and the campaign section
// as run (after --runs).
std::string ResolvedCampaignYaml(const BatchInputs& in) {
  YAML::Node camp;
  camp["runs"] = in.c.runs;
  camp["seed"] = in.c.seed;
  for (const auto& d : in.c.vary) camp["vary"][d.path][d.kind] = d.values;
  YAML::Node wrap;
  wrap["campaign"] = camp;
  return scenarios::ResolvedScenarioYaml(in.base) + EmitYaml(wrap);
}

// Removes what a batch killed while writing left: the temporaries of WriteFileAtomic
// (runs.csv.tmp.PID, summary.json.tmp.PID, ..., traces/run_NNNNN.csv.tmp.PID). Called under
// DIR's lock, so no other batch is writing them.
void RemoveUnfinishedWrites(const std::string& out_dir) {
  auto sweep = [](const fs::path& dir, auto ours) {
    std::error_code ec;
    for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
      const std::string name = it->path().filename().string();
      if (IsAtomicTemporary(name) && ours(name) && it->is_regular_file(ec)) fs::remove(it->path(), ec);
    }
  };
  sweep(out_dir, [](const std::string& name) {
    for (const char* f : {"runs.csv.", "summary.json.", "scenario.resolved.yaml."})
      if (name.rfind(f, 0) == 0) return true;
    return false;
  });
  sweep(fs::path(out_dir) / "traces", [](const std::string& name) { return name.rfind("run_", 0) == 0; });
}

}  // namespace

BatchInputs LoadInputs(const BatchOptions& o) {
  BatchInputs in;
  {
    scenarios::ScenarioFile file = scenarios::LoadScenarioFile(o.scenario_path);
    in.base = std::move(file.scenario);
    in.c = std::move(file.campaign);
  }
  if (!o.policy_override.empty()) scenarios::OverridePolicy(&in.base, o.policy_override);
  if (o.runs_override > 0) in.c.runs = o.runs_override;
  {
    const Scenario first = scenarios::ScenarioForRun(in.base, in.c, scenarios::PlanRun(in.c, 0));
    if (first.policy.present()) (void)flight::MakePolicy(first);  // bad policy files fail here
  }
  in.header = CsvHeader(in.c);
  in.radii = in.base.target.radius_m + in.base.vehicle.params.collision_radius_m;
  return in;
}

Previous ReadPrevious(const BatchOptions& o, const BatchInputs& in) {
  const std::string csv_path = (fs::path(o.out_dir) / "runs.csv").string();
  const std::string resolved_path = (fs::path(o.out_dir) / "scenario.resolved.yaml").string();
  const int total = in.c.total_runs();
  std::vector<char> done(total, 0);
  Previous p;
  if (fs::exists(csv_path)) {
    if (!o.resume)
      throw InputError(csv_path + ": exists; pass --resume to continue that campaign, or choose another --out");
    // Only the same campaign may continue: same resolved scenario (files it uses included),
    // same runs, seed and distributions; otherwise rows of two campaigns would mix.
    std::ifstream prev_yaml(resolved_path, std::ios::binary);
    const std::string prev_text{std::istreambuf_iterator<char>(prev_yaml), std::istreambuf_iterator<char>()};
    if (!prev_yaml.is_open() || prev_text != ResolvedCampaignYaml(in))
      throw InputError(resolved_path + (prev_yaml.is_open() ? ": differs from" : ": missing; cannot check") +
                       " this scenario and campaign (changed scenario or vehicle file, --runs, seed or "
                       "distributions?); cannot resume, choose another --out");
    std::ifstream f(csv_path, std::ios::binary);
    const std::string text{std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
    if (!f.is_open() || f.bad()) throw InputError(csv_path + ": cannot read");
    ResumeRows rows = ParseResumeRows(text, in.header, total, csv_path);
    done = std::move(rows.done);
    p.kept = std::move(rows.kept);
    // Runs the process died in (a crashing plug-in): recorded, not flown again.
    for (const auto& [run, signal] : ReadCrashJournal(CrashJournalPath(o.out_dir), total))
      if (!done[run]) {
        p.crashed.emplace_back(run, signal);
        done[run] = 1;
      }
  }
  for (int i = 0; i < total; ++i)
    if (!done[i]) p.pending.push_back(i);
  return p;
}

std::string CrashJournalPath(const std::string& out_dir) {
  return (fs::path(out_dir) / kCrashJournalName).string();
}

AppendFile CreateOutputs(const BatchOptions& o, const BatchInputs& in, const Previous& prev) {
  const std::string csv_path = (fs::path(o.out_dir) / "runs.csv").string();
  EnsureDirectory(o.out_dir);
  RemoveUnfinishedWrites(o.out_dir);
  // A fresh campaign (no runs.csv) in a DIR an earlier one left a journal in: not its crashes.
  if (prev.kept.empty()) {
    std::error_code ec;
    fs::remove(CrashJournalPath(o.out_dir), ec);
  }
  if (o.traces) EnsureDirectory((fs::path(o.out_dir) / "traces").string());
  WriteFileAtomic((fs::path(o.out_dir) / "scenario.resolved.yaml").string(), ResolvedCampaignYaml(in));
  WriteFileAtomic(csv_path, prev.kept.empty() ? in.header : prev.kept);
  return AppendFile(csv_path);
}

}  // namespace isim::campaign
