// Faults in the loop stay contained (issue 13, item 7): a policy that returns NaN, throws or
// returns an error status, a CVODE failure, a non-finite state and a sampled scenario outside
// a field's range each end their own run with their reason; the campaign goes on, and
// summary.json counts them (run errors apart from the outcomes, policy errors as misses).
#include <filesystem>
#include <functional>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "../support/cli_runner.hpp"

namespace {

namespace fs = std::filesystem;
using isim::testing::Slurp;
const std::string kCli = ISIM_CLI;
const std::string kVehicle = std::string(ISIM_SOURCE_DIR) + "/scenarios/vehicles/paper_quad.yaml";
const std::string kNetwork = std::string(ISIM_SOURCE_DIR) + "/policy/networks/paper_ibvs.json";

struct Row {
  std::map<std::string, std::string> f;
  const std::string& operator[](const std::string& k) const { return f.at(k); }
};

// The CSV fields of one line (the message is quoted; no quotes elsewhere).
std::vector<std::string> Split(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  bool q = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (q && c == '"' && i + 1 < line.size() && line[i + 1] == '"') cur += '"', ++i;
    else if (c == '"') q = !q;
    else if (c == ',' && !q) out.push_back(cur), cur.clear();
    else cur += c;
  }
  out.push_back(cur);
  return out;
}

std::vector<Row> ReadRows(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  const auto cols = Split(line);
  std::vector<Row> rows;
  while (std::getline(in, line)) {
    const auto v = Split(line);
    EXPECT_EQ(v.size(), cols.size()) << line;
    Row r;
    for (std::size_t i = 0; i < cols.size() && i < v.size(); ++i) r.f[cols[i]] = v[i];
    rows.push_back(r);
  }
  return rows;
}

// A campaign of the paper's flight with `extra` YAML appended; returns its folder.
std::string Scenario(const std::string& name, const std::string& policy, const std::string& extra) {
  const std::string dir = isim::testing::FreshPath("isim_faults_", name);
  fs::create_directories(dir);
  std::ofstream(dir + "/scenario.yaml") << "name: " << name << "\nvehicle: " << kVehicle
                                        << "\nduration_s: 8\n"
                                           "initial: {position_ned_m: [0, 0, -10]}\n"
                                           "target: {present: true, position_ned_m: [40, 5, -13], radius_m: 0.15}\n"
                                           "camera: {rate_hz: 10}\n"
                                           "sensor: {source: oracle, conversion: exact}\n"
                                        << policy << extra;
  return dir;
}

const std::string kPaperPolicy = "policy: {type: paper_nn, params: {policy_file: " + kNetwork + "}}\n";

isim::testing::CliOutcome Batch(const std::string& dir) {
  return isim::testing::RunCommand(kCli, "batch " + dir + "/scenario.yaml --no-progress --jobs 2 --out " + dir + "/out");
}

nlohmann::json Summary(const std::string& dir) { return nlohmann::json::parse(Slurp(dir + "/out/summary.json")); }

TEST(FaultsInTheLoop, PolicyNanThrowAndErrorStatusEndTheirRunsAsPolicyErrors) {
  const std::string dir = Scenario("policy", std::string("policy: {type: plugin, params: {path: ") + ISIM_FAULT_PLUGIN + "}}\n",
                                   "campaign: {runs: 16, seed: 3}\n");
  const auto r = Batch(dir);
  ASSERT_EQ(r.code, 0) << r.output;
  const auto rows = ReadRows(dir + "/out/runs.csv");
  ASSERT_EQ(rows.size(), 16u);
  // The plug-in picks its mode from the seed the host gives it (derived from the run's seed);
  // every run is either a working one or ends with exactly its fault's message.
  const char* kinds[] = {"returned a non-finite action", "thrown on purpose", "error status on purpose"};
  std::map<std::string, int> faults_seen;
  int faults = 0, hits = 0;
  for (const auto& row : rows) {
    const std::string& term = row["termination"];
    const std::string& msg = row["message"];
    EXPECT_FALSE(term == "run_error" || term == "integrator_failure" || term == "non_finite_state") << msg;
    int matched = 0;
    for (const char* k : kinds)
      if (msg.find(k) != std::string::npos) ++matched, ++faults_seen[k];
    EXPECT_EQ(term == "policy_error", matched == 1) << term << ": " << msg;
    if (term != "policy_error") {
      hits += term == "hit";
      continue;
    }
    ++faults;
    EXPECT_EQ(row["hit"], "0");
    // The fault came 0.5 s after the policy's first tick (1 s): the run flew until then.
    EXPECT_GT(std::stod(row["t_end_s"]), 1.4) << msg;
  }
  EXPECT_EQ(faults_seen.size(), 3u) << "16 seeds should exercise every fault";
  EXPECT_GT(static_cast<int>(rows.size()) - faults, 0) << "and some working runs";
  const auto j = Summary(dir);
  EXPECT_EQ(j["runs"], 16);
  EXPECT_EQ(j["valid_runs"], 16);  // a failing policy is the policy's miss, not a run error
  EXPECT_EQ(j["run_errors"], 0);
  EXPECT_EQ(j["terminations"]["policy_error"], faults);
  EXPECT_EQ(j["hits"], hits);
  EXPECT_DOUBLE_EQ(j["success_rate"].get<double>(), hits / 16.0);
}

// Checks a campaign whose runs end as run errors by `want(row)` ("" for a valid run): each such
// row has that termination, the others are valid, and summary.json counts both.
void ExpectRunErrors(const std::string& dir, std::size_t runs, std::size_t kinds,
                     const std::function<std::string(const Row&)>& want_of) {
  const auto r = Batch(dir);
  ASSERT_EQ(r.code, 0) << r.output;
  const auto rows = ReadRows(dir + "/out/runs.csv");
  ASSERT_EQ(rows.size(), runs);
  int errors = 0, valid = 0, hits = 0;
  std::map<std::string, int> seen;
  for (const auto& row : rows) {
    const std::string& term = row["termination"];
    const std::string& msg = row["message"];
    const std::string want = want_of(row);
    if (!want.empty()) {
      ++errors;
      ++seen[want];
      EXPECT_EQ(term, want) << "run " << row["run"] << ": " << msg;
    } else {
      ++valid;
      EXPECT_FALSE(term == "run_error" || term == "integrator_failure" || term == "non_finite_state")
          << "run " << row["run"] << ": " << msg;
      hits += row["hit"] == "1";
    }
  }
  EXPECT_EQ(seen.size(), kinds) << "each kind of run error should occur";
  const auto j = Summary(dir);
  EXPECT_EQ(j["runs"], runs);
  EXPECT_EQ(j["run_errors"], errors);
  EXPECT_EQ(j["valid_runs"], valid);
  EXPECT_EQ(j["hits"], hits);
  ASSERT_GT(valid, 0);
  EXPECT_DOUBLE_EQ(j["success_rate"].get<double>(), static_cast<double>(hits) / valid);
  ASSERT_EQ(j["run_error_list"].size(), static_cast<std::size_t>(errors));
  EXPECT_TRUE(j["run_error_list_complete"].get<bool>());
  for (const auto& e : j["run_error_list"]) {
    const auto& row = rows.at(e["run"].get<int>());
    EXPECT_EQ(e["termination"], row["termination"]);
    EXPECT_EQ(e["message"], row["message"]);
  }
}

TEST(FaultsInTheLoop, CvodeFailuresAndBadSamplesAreRunErrorsNotMisses) {
  // max_num_steps 1 makes CVODE give up on its first tick; a normal mass of sd 1 kg about
  // 1.1 kg samples negative masses (outside the field's range) and a few too heavy to lift.
  const std::string dir = Scenario("cvode", kPaperPolicy,
                                   "integrator: {type: cvode}\n"
                                   "campaign:\n  runs: 24\n  seed: 5\n  vary:\n"
                                   "    integrator.max_num_steps: {choice: [1, 20000, 20000, 20000]}\n"
                                   "    vehicle.mass_kg: {normal: [1.1, 1.0]}\n");
  ExpectRunErrors(dir, 24, 2, [](const Row& row) -> std::string {
    const double mass = std::stod(row["vehicle.mass_kg"]);
    const std::string& msg = row["message"];
    if (!(mass > 0) || mass * 9.80665 / (4 * 11.5) >= 1) {  // paper_quad's rotors
      EXPECT_NE(msg.find("sampled values make the scenario invalid"), std::string::npos) << msg;
      EXPECT_NE(msg.find(mass > 0 ? "'vehicle'" : "'vehicle.mass_kg'"), std::string::npos) << msg;
      return "run_error";
    }
    if (std::stod(row["integrator.max_num_steps"]) == 1) {
      EXPECT_NE(msg.find("CVODE"), std::string::npos) << msg;
      return "integrator_failure";
    }
    return "";
  });
}

TEST(FaultsInTheLoop, NonFiniteStateIsARunErrorNotAMiss) {
  // An inertia of 1e-300 kg m^2 turns the first control torque into an infinite angular
  // acceleration; the fixed-step integrator carries it into the state.
  const std::string dir = Scenario("nonfinite", kPaperPolicy,
                                   "integrator: {type: rk4}\n"
                                   "campaign:\n  runs: 12\n  seed: 2\n  vary:\n"
                                   "    vehicle.inertia_kgm2[0]: {choice: [0.0076, 0.0076, 1.0e-300]}\n");
  ExpectRunErrors(dir, 12, 1, [](const Row& row) -> std::string {
    return std::stod(row["vehicle.inertia_kgm2[0]"]) < 1e-100 ? "non_finite_state" : "";
  });
}

// fly of a run that ends in a run error exits 1, says why, and still writes the run's files.
TEST(FaultsInTheLoop, FlyOfARunErrorExitsOneAndKeepsItsFiles) {
  const std::string dir = Scenario("flyerr", kPaperPolicy, "integrator: {type: cvode, max_num_steps: 1}\n");
  const auto r = isim::testing::RunCommand(kCli, "fly " + dir + "/scenario.yaml --out " + dir + "/fly");
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("the run ended in a run error (integrator_failure)"), std::string::npos) << r.output;
  const auto j = nlohmann::json::parse(Slurp(dir + "/fly/result.json"));
  EXPECT_EQ(j["termination"], "integrator_failure");
  EXPECT_TRUE(fs::exists(dir + "/fly/trajectory.csv"));
  // The same scenario flown without the step limit exits 0, whatever its outcome.
  const std::string ok = Scenario("flyok", kPaperPolicy, "");
  EXPECT_EQ(isim::testing::RunCommand(kCli, "fly " + ok + "/scenario.yaml --out " + ok + "/fly").code, 0);
}

TEST(FaultsInTheLoop, ACampaignOfOnlyRunErrorsExitsOneWithTheFirstReason) {
  const std::string dir = Scenario("allerr", kPaperPolicy,
                                   "integrator: {type: cvode, max_num_steps: 1}\ncampaign: {runs: 3}\n");
  const auto r = Batch(dir);
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("every run ended in a run error"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("run 0: integrator_failure: CVODE"), std::string::npos) << r.output;
  // The finished results are kept: every row, and the summary that says why.
  EXPECT_EQ(ReadRows(dir + "/out/runs.csv").size(), 3u);
  const auto j = Summary(dir);
  EXPECT_EQ(j["valid_runs"], 0);
  EXPECT_EQ(j["run_errors"], 3);
  EXPECT_TRUE(j["success_rate"].is_null());
  EXPECT_TRUE(j["success_rate_ci95"].is_null());
}

}  // namespace
