// Monte-Carlo campaigns: sampling, thread-count independence, resume, summary statistics,
// bad distributions.
#include <fcntl.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "../support/cli_runner.hpp"
#include "isim/campaign/run_one.hpp"
#include "isim/campaign/statistics.hpp"
#include "isim/base/yaml_archive.hpp"
#include "isim/base/errors.hpp"
#include "isim/scenarios/scenario_file.hpp"

namespace isim::campaign {
using scenarios::LoadScenario;
using scenarios::LoadScenarioFromNode;
using scenarios::Scenario;
using scenarios::CampaignSpec;
using scenarios::RunSpec;
using scenarios::LoadCampaign;
using scenarios::PlanRun;
using scenarios::ScenarioForRun;
using flight::FlyScenario;
namespace {

namespace fs = std::filesystem;
const std::string kCli = ISIM_CLI;
const std::string kPaper = std::string(ISIM_SOURCE_DIR) + "/scenarios/paper_balloon_15ms.yaml";

int Cli(const std::string& args, std::string* out = nullptr) {
  const auto r = isim::testing::RunCommand(kCli, args);
  if (out) *out = r.output;
  return r.code;
}

using isim::testing::Slurp;

std::string Fresh(const std::string& name) { return isim::testing::FreshPath("isim_batch_", name); }

TEST(Wilson, MatchesKnownIntervals) {
  double lo, hi;
  WilsonInterval(20, 20, &lo, &hi);  // all successes: (0.8389, 1]
  EXPECT_NEAR(lo, 0.83887, 1e-4);
  EXPECT_DOUBLE_EQ(hi, 1.0);
  WilsonInterval(50, 100, &lo, &hi);
  EXPECT_NEAR(lo, 0.40383, 1e-4);
  EXPECT_NEAR(hi, 0.59617, 1e-4);
  // No successes: the lower bound is exactly 0 (it printed as 6.93889e-18 for 0/50), the upper
  // z^2 / (n + z^2).
  for (int n : {1, 7, 50, 1000}) {
    WilsonInterval(0, n, &lo, &hi);
    EXPECT_EQ(lo, 0.0) << n;
    const double z2 = 1.959963984540054 * 1.959963984540054;
    EXPECT_NEAR(hi, z2 / (n + z2), 1e-12) << n;
    WilsonInterval(n, n, &lo, &hi);
    EXPECT_EQ(hi, 1.0) << n;
    EXPECT_NEAR(lo, n / (n + z2), 1e-12) << n;
  }
}

TEST(Campaign, SamplingDependsOnlyOnSeedAndIndex) {
  const YAML::Node root = LoadYamlNode(kPaper);
  const Scenario base = LoadScenarioFromNode(root, kPaper);
  const CampaignSpec c = LoadCampaign(root, kPaper, base);
  ASSERT_EQ(c.vary.size(), 3u);
  const RunSpec a = PlanRun(c, 17), b = PlanRun(c, 17), other = PlanRun(c, 18);
  EXPECT_EQ(a.values, b.values);
  EXPECT_NE(a.values, other.values);
  // Values land in their ranges and in the run's scenario.
  double lo = 1e9, hi = -1e9;
  for (int i = 0; i < 500; ++i) {
    const double e = PlanRun(c, i).values[1];
    lo = std::min(lo, e);
    hi = std::max(hi, e);
  }
  EXPECT_GE(lo, -8.0);
  EXPECT_LE(hi, 8.0);
  EXPECT_LT(lo, -7.0);  // the range is covered
  EXPECT_GT(hi, 7.0);
  const Scenario s = ScenarioForRun(base, c, a);
  EXPECT_EQ(s.target.position_ned_m[1], a.values[1]);
}

TEST(Campaign, GridSweepEnumeratesCells) {
  CampaignSpec c;
  c.runs = 2;
  c.vary = {{"a", "grid", {1, 2, 3}}, {"b", "uniform", {0, 1}}, {"c", "grid", {10, 20}}};
  ASSERT_EQ(c.cells(), 6);
  ASSERT_EQ(c.total_runs(), 12);
  std::set<std::pair<double, double>> seen;
  for (int i = 0; i < 12; ++i) {
    const RunSpec r = PlanRun(c, i);
    EXPECT_EQ(r.cell, i / 2);
    seen.insert({r.values[0], r.values[2]});
  }
  EXPECT_EQ(seen.size(), 6u);
}

TEST(Batch, JobsOneAndTwoGiveIdenticalRunsCsv) {
  const std::string a = Fresh("j1"), b = Fresh("j2");
  ASSERT_EQ(Cli("batch " + kPaper + " --runs 6 --jobs 1 --no-progress --out " + a), 0);
  ASSERT_EQ(Cli("batch " + kPaper + " --runs 6 --jobs 2 --no-progress --out " + b), 0);
  const std::string ra = Slurp(a + "/runs.csv");
  EXPECT_EQ(std::count(ra.begin(), ra.end(), '\n'), 7);
  EXPECT_EQ(ra, Slurp(b + "/runs.csv"));
  const auto j = nlohmann::json::parse(Slurp(a + "/summary.json"));
  for (const char* k : {"runs", "hits", "success_rate", "success_rate_ci95", "miss_distance_m", "cep_m"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(j["runs"], 6);
  EXPECT_TRUE(fs::exists(a + "/scenario.resolved.yaml"));
}

// The miss distances of 20 runs of the paper campaign: the default integrator (RK4) and CVODE's
// default tolerances agree with the tight CVODE-BDF reference within 1 mm.
TEST(Campaign, MissDistancesAgreeWithTheTightReference) {
  const YAML::Node root = LoadYamlNode(kPaper);
  Scenario base = scenarios::LoadScenarioFromNode(root, kPaper);
  const CampaignSpec c = LoadCampaign(root, kPaper, base);
  ASSERT_EQ(base.integrator.type, "rk4");
  Scenario ref = base, cv = base;
  ref.integrator = sim::IntegratorConfig::Reference();
  cv.integrator.type = "cvode";
  double worst_rk4 = 0, worst_cv = 0;
  for (int i = 0; i < 20; ++i) {
    const RunSpec r = PlanRun(c, i);
    const RunRecord a = FlyRun(base, c, r), b = FlyRun(ref, c, r), d = FlyRun(cv, c, r);
    ASSERT_TRUE(a.intercept.measured && b.intercept.measured && d.intercept.measured) << a.message << b.message;
    EXPECT_EQ(a.termination, b.termination) << "run " << i;
    worst_rk4 = std::max(worst_rk4, std::abs(a.intercept.miss_distance_m - b.intercept.miss_distance_m));
    worst_cv = std::max(worst_cv, std::abs(d.intercept.miss_distance_m - b.intercept.miss_distance_m));
  }
  EXPECT_LT(worst_rk4, 1e-3);
  EXPECT_LT(worst_cv, 1e-3);
  RecordProperty("rk4_worst_miss_difference_m", std::to_string(worst_rk4));
  RecordProperty("cvode_worst_miss_difference_m", std::to_string(worst_cv));
}

// What is recorded never changes what is simulated: the paper campaign without traces, and
// with its log at 37 Hz and at 1 Hz (no column of runs.csv describes the log), gives the same
// runs.csv (and traces and summary) as at the default 100 Hz with traces.
TEST(Batch, LogRateDoesNotChangeTheRuns) {
  const std::string ref = Fresh("log100");
  ASSERT_EQ(Cli("batch " + kPaper + " --runs 6 --jobs 2 --no-progress --out " + ref), 0);
  // Without traces: the same rows.
  const std::string bare = Fresh("notraces");
  ASSERT_EQ(Cli("batch " + kPaper + " --runs 6 --jobs 2 --no-progress --no-traces --out " + bare), 0);
  EXPECT_EQ(Slurp(bare + "/runs.csv"), Slurp(ref + "/runs.csv"));
  const std::string text = Slurp(kPaper);
  ASSERT_EQ(text.find("\nrates:"), std::string::npos);
  for (const int hz : {37, 1}) {
    const std::string dir = Fresh("log" + std::to_string(hz));
    const std::string sdir = Fresh("scn" + std::to_string(hz));
    fs::create_directories(sdir);
    const std::string scn = sdir + "/paper_log.yaml";
    {
      std::ofstream f(scn);
      f << text << "\nrates: {log_hz: " << hz << "}\n";
    }
    const int rc = Cli("batch " + scn + " --runs 6 --jobs 2 --no-progress --out " + dir);
    fs::remove(scn);
    ASSERT_EQ(rc, 0);
    EXPECT_EQ(Slurp(dir + "/runs.csv"), Slurp(ref + "/runs.csv")) << hz << " Hz";
    for (int r = 0; r < 6; ++r) {
      char name[32];
      std::snprintf(name, sizeof name, "/traces/run_%05d.csv", r);
      EXPECT_EQ(Slurp(dir + name), Slurp(ref + name)) << hz << " Hz, run " << r;
    }
    auto a = nlohmann::json::parse(Slurp(dir + "/summary.json")), b = nlohmann::json::parse(Slurp(ref + "/summary.json"));
    a.erase("scenario_file");
    b.erase("scenario_file");
    EXPECT_EQ(a, b) << hz << " Hz";
  }
}

TEST(Batch, ResumeAfterInterruptionGivesTheSameRunsCsv) {
  const std::string full = Fresh("full"), cut = Fresh("cut");
  ASSERT_EQ(Cli("batch " + kPaper + " --runs 8 --jobs 2 --no-progress --out " + full), 0);
  const std::string csv = Slurp(full + "/runs.csv");
  // An interrupted campaign: header, three finished rows and half of the fourth.
  std::size_t pos = 0;
  for (int i = 0; i < 4; ++i) pos = csv.find('\n', pos) + 1;
  const std::size_t next = csv.find('\n', pos);
  fs::create_directories(cut);
  fs::copy_file(full + "/scenario.resolved.yaml", cut + "/scenario.resolved.yaml");  // written first
  {
    std::ofstream f(cut + "/runs.csv", std::ios::binary);
    f << csv.substr(0, pos) << csv.substr(pos, (next - pos) / 2);
  }
  std::string out;
  EXPECT_EQ(Cli("batch " + kPaper + " --runs 8 --jobs 1 --no-progress --out " + cut, &out), 2) << out;
  EXPECT_NE(out.find("--resume"), std::string::npos) << out;
  ASSERT_EQ(Cli("batch " + kPaper + " --runs 8 --jobs 2 --resume --no-progress --out " + cut), 0);
  EXPECT_EQ(Slurp(cut + "/runs.csv"), csv);
  EXPECT_EQ(Slurp(cut + "/summary.json"), Slurp(full + "/summary.json"));
}

// Kept rows whose fields do not read back as written (found by fuzzing, tests/fuzz/): a cell
// 'x' is damage, so --resume redoes that row and the rest (it used to end in "failure: stoi");
// a cell past the grid's last (50 of 27) no longer indexes the summary's grids (it read beyond
// them): the summary takes each run's cell from its index.
TEST(Batch, ResumeRedoesGarbledRowsAndTheSummaryTakesCellsFromRunIndices) {
  const std::string sweep = std::string(ISIM_SOURCE_DIR) + "/scenarios/offset_sweep.yaml";
  const std::string full = Fresh("grid_full");
  ASSERT_EQ(Cli("batch " + sweep + " --runs 1 --no-traces --no-progress --out " + full), 0);
  const std::string csv = Slurp(full + "/runs.csv");
  std::vector<std::string> lines;
  std::istringstream in(csv);
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  ASSERT_EQ(lines.size(), 28u);  // header + 27 cells
  auto with_cell = [&](std::size_t row, const std::string& cell) {
    std::string l = lines[row];
    const std::size_t a = l.find(',') + 1, b = l.find(',', a);
    return l.replace(a, b - a, cell);
  };
  for (const std::string cell : {"x", "50"}) {
    const std::string cut = Fresh("grid_cut_" + cell);
    fs::create_directories(cut);
    fs::copy_file(full + "/scenario.resolved.yaml", cut + "/scenario.resolved.yaml");
    {
      std::ofstream f(cut + "/runs.csv", std::ios::binary);
      f << lines[0] << "\n" << lines[1] << "\n" << with_cell(2, cell) << "\n";
      for (std::size_t i = 3; i <= 10; ++i) f << lines[i] << "\n";
    }
    std::string out;
    ASSERT_EQ(Cli("batch " + sweep + " --runs 1 --resume --no-traces --no-progress --out " + cut, &out), 0) << out;
    if (cell == "x") {
      EXPECT_EQ(Slurp(cut + "/runs.csv"), csv);
      EXPECT_EQ(Slurp(cut + "/summary.json"), Slurp(full + "/summary.json"));
    } else {  // a number: kept as it is, but the summary counts the run in its own cell
      EXPECT_EQ(Slurp(cut + "/summary.json"), Slurp(full + "/summary.json"));
    }
  }
}

TEST(Batch, RenderedRunsDoNotDependOnRendererReuse) {
  // One thread flies all three runs on one reused renderer; three threads fly one each on
  // renderers of their own: the same rows.
  const std::string scn = std::string(ISIM_TEST_DATA) + "/paper_rendered.yaml";
  const std::string a = Fresh("reuse1"), b = Fresh("reuse3");
  ASSERT_EQ(Cli("batch " + scn + " --runs 3 --jobs 1 --no-progress --out " + a), 0);
  ASSERT_EQ(Cli("batch " + scn + " --runs 3 --jobs 3 --no-progress --out " + b), 0);
  EXPECT_EQ(Slurp(a + "/runs.csv"), Slurp(b + "/runs.csv"));
  EXPECT_EQ(Slurp(a + "/traces/run_00002.csv"), Slurp(b + "/traces/run_00002.csv"));
}

TEST(Batch, ResumeRefusesAnotherCampaign) {
  const std::string d = Fresh("other");
  ASSERT_EQ(Cli("batch " + kPaper + " --runs 3 --jobs 2 --no-progress --out " + d), 0);
  const std::string csv = Slurp(d + "/runs.csv");
  // Different --runs: the rows would belong to another plan.
  std::string out;
  EXPECT_EQ(Cli("batch " + kPaper + " --runs 4 --resume --no-progress --out " + d, &out), 2) << out;
  EXPECT_NE(out.find("scenario.resolved.yaml: differs"), std::string::npos) << out;
  EXPECT_EQ(Slurp(d + "/runs.csv"), csv);
  // Without the resolved scenario there is nothing to check against.
  fs::remove(d + "/scenario.resolved.yaml");
  EXPECT_EQ(Cli("batch " + kPaper + " --runs 3 --resume --no-progress --out " + d, &out), 2) << out;
  EXPECT_NE(out.find("scenario.resolved.yaml: missing"), std::string::npos) << out;
  EXPECT_EQ(Slurp(d + "/runs.csv"), csv);
}

// While one batch writes DIR, a second one (as if started twice, with or without --resume) must
// stop without touching it; once the first is gone the second can resume.
TEST(Batch, SecondBatchOnABusyDirectoryStops) {
  const std::string d = Fresh("busy");
  ASSERT_EQ(Cli("batch " + kPaper + " --runs 3 --jobs 2 --no-progress --out " + d), 0);
  const std::string csv = Slurp(d + "/runs.csv");
  const int fd = ::open(d.c_str(), O_RDONLY | O_DIRECTORY);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);  // what a running batch holds
  for (const char* extra : {" --resume", ""}) {
    std::string out;
    EXPECT_EQ(Cli("batch " + kPaper + " --runs 3 --no-progress --out " + d + extra, &out), 2) << out;
    EXPECT_NE(out.find("another interceptsim batch is writing here"), std::string::npos) << out;
    EXPECT_EQ(Slurp(d + "/runs.csv"), csv);
  }
  ::close(fd);
  std::string out;
  EXPECT_EQ(Cli("batch " + kPaper + " --runs 3 --resume --no-progress --out " + d, &out), 0) << out;
  EXPECT_EQ(Slurp(d + "/runs.csv"), csv);
}

TEST(Batch, SummaryMatchesRunsCsv) {
  const std::string d = Fresh("sum");
  ASSERT_EQ(Cli("batch " + kPaper + " --runs 5 --jobs 2 --no-progress --out " + d), 0);
  std::ifstream f(d + "/runs.csv");
  std::string line;
  std::getline(f, line);
  std::vector<double> miss;
  int hits = 0;
  while (std::getline(f, line)) {
    std::vector<std::string> c;
    std::stringstream ss(line);
    std::string x;
    while (std::getline(ss, x, ',')) c.push_back(x);
    hits += c[4] == "1";
    miss.push_back(std::stod(c[5]));
  }
  std::sort(miss.begin(), miss.end());
  const auto j = nlohmann::json::parse(Slurp(d + "/summary.json"));
  EXPECT_EQ(j["hits"].get<int>(), hits);
  EXPECT_DOUBLE_EQ(j["miss_distance_m"]["median"].get<double>(), miss[2]);
  EXPECT_DOUBLE_EQ(j["miss_distance_m"]["max"].get<double>(), miss[4]);
  EXPECT_DOUBLE_EQ(j["cep_m"].get<double>(), miss[2]);
}

TEST(Batch, BadDistributionsExitTwoNamingTheKeyAndWriteNothing) {
  const std::pair<const char*, const char*> cases[] = {
      {"bad_uniform.yaml", "'campaign.vary.target.position_ned_m[1]': uniform low 8 is above high -8"},
      {"bad_path.yaml", "'campaign.vary.target.positon_ned_m[1]': no such field"},
  };
  for (const auto& [file, msg] : cases) {
    const std::string d = Fresh(std::string("bad_") + file);
    std::string out;
    EXPECT_EQ(Cli("batch " + std::string(ISIM_TEST_DATA) + "/" + file + " --out " + d, &out), 2) << out;
    EXPECT_NE(out.find(msg), std::string::npos) << out;
    EXPECT_FALSE(fs::exists(d)) << file;
  }
}

}  // namespace
}  // namespace isim::campaign
