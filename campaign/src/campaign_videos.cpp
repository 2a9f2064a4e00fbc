#include "isim/campaign/campaign_videos.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>

#include <nlohmann/json.hpp>

#include "isim/campaign/run_one.hpp"
#include "isim/flight/fly.hpp"
#include "isim/base/atomic_file.hpp"
#include "isim/base/json_archive.hpp"
#include "isim/base/yaml_archive.hpp"
#include "isim/base/errors.hpp"
#include "isim/scenarios/scenario_file.hpp"
#include "runs_csv.hpp"

namespace isim::campaign {

namespace fs = std::filesystem;

namespace {

struct Measured {
  int run;
  double miss;
};

// Runs of runs.csv with a miss distance, sorted by it (ties: run number).
std::vector<Measured> ReadMisses(const std::string& csv_path) {
  const RunsTable t = ReadRunsCsv(csv_path);
  const std::size_t c_run = t.Column("run"), c_miss = t.Column("miss_distance_m");
  std::vector<Measured> m;
  for (const auto& f : t.rows)
    if (!f[c_miss].empty()) m.push_back({std::stoi(f[c_run]), std::stod(f[c_miss])});
  std::sort(m.begin(), m.end(), [](const Measured& a, const Measured& b) {
    return a.miss != b.miss ? a.miss < b.miss : a.run < b.run;
  });
  return m;
}

}  // namespace

void CheckCampaignVideos(const CampaignVideoOptions& o) {
  if (o.count < 1 || o.count > 3) throw InputError("--videos: expected 1, 2 or 3, got " + std::to_string(o.count));
  const Scenario s = scenarios::LoadScenario(o.scenario_path);
  if (!s.policy.present()) throw InputError(o.scenario_path + ": --videos needs a scenario with a policy");
  const std::string backend = o.video.backend.empty() ? s.sensor.render.backend : o.video.backend;
  if (backend == "null")
    throw InputError(o.scenario_path + ": key 'sensor.render.backend': --videos needs a GL back-end, not null");
}

int WriteCampaignVideos(const CampaignVideoOptions& o) {
  CheckCampaignVideos(o);
  const auto runs = ReadMisses((fs::path(o.out_dir) / "runs.csv").string());
  if (runs.empty()) throw InputError(o.out_dir + "/runs.csv: no run with a miss distance to film");
  std::vector<std::pair<std::string, Measured>> picks;
  const Measured best = runs.front(), worst = runs.back(), median = runs[(runs.size() - 1) / 2];
  if (o.count != 2) picks.push_back({"median", median});
  if (o.count >= 2) {
    picks.insert(picks.begin(), {"best", best});
    picks.push_back({"worst", worst});
  }

  scenarios::ScenarioFile file = scenarios::LoadScenarioFile(o.scenario_path);
  const Scenario& base = file.scenario;
  CampaignSpec& c = file.campaign;
  if (o.runs_override > 0) c.runs = o.runs_override;
  const fs::path vdir = fs::path(o.out_dir) / "videos";
  EnsureDirectory(vdir.string());
  nlohmann::json index;
  index["videos"] = nlohmann::json::array();
  for (const auto& [label, m] : picks) {
    const RunSpec spec = scenarios::PlanRun(c, m.run);
    Scenario s = scenarios::ScenarioForRun(base, c, spec);
    flight::TrajectoryRecorder traj;
    flight::InterceptSummary icpt;
    flight::PolicyTrace trace;
    std::vector<render::SensorOutput> track;
    flight::FlyRecord rec{&traj, &icpt, &trace, &track};
    flight::FlyScenario(s, spec.seed, rec);
    if (ExactNumber(icpt.miss_distance_m) != ExactNumber(m.miss))
      throw std::runtime_error("run " + std::to_string(m.run) + " re-flown for its video missed by " +
                               ExactNumber(icpt.miss_distance_m) + " m, runs.csv says " + ExactNumber(m.miss) +
                               " m: the campaign is not reproducible here (different build or scenario files?)");
    char stem[48];
    std::snprintf(stem, sizeof stem, "run_%05d_%s", m.run, label.c_str());
    const std::string onboard = (vdir / (std::string(stem) + ".mp4")).string();
    const std::string chase = flight::ChasePathFor(onboard);
    flight::VideoOptions vo = o.video;
    if (vo.title.empty()) vo.title = s.name + " run " + std::to_string(m.run) + " (" + label + ")";
    const flight::VideoResult v = flight::WriteRunVideos(s, spec.seed, traj.samples, trace, track, onboard, chase, vo);
    nlohmann::json e = JsonWriter::WriteStruct(v);
    e["label"] = label;
    e["run"] = m.run;
    e["miss_distance_m"] = m.miss;
    e["onboard"] = fs::relative(onboard, o.out_dir).string();
    e["chase"] = fs::relative(chase, o.out_dir).string();
    index["videos"].push_back(e);
    std::cerr << "videos: run " << m.run << " (" << label << ", miss " << m.miss << " m): " << v.frames
              << " frames -> " << onboard << "\n";
  }
  WriteFileAtomic((vdir / "index.json").string(), index.dump(2) + "\n");
  return static_cast<int>(picks.size());
}

}  // namespace isim::campaign
