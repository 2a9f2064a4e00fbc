// The policy trace's CSV: without the tracker, the 25 documented columns; with sensor.tracker on,
// a last column target_coasted that marks exactly the reports that were the tracker's
// prediction. On the oracle sensor the dropouts are independent draws of a known probability, so
// the share of coasted reports is known: 0 without dropouts, about p with them (a confirmed track
// coasts through each dropped frame; losing it takes six misses in a row, p^6 ~ 7e-4).
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "isim/flight/fly.hpp"
#include "isim/flight/policy_trace.hpp"
#include "isim/scenarios/scenario_file.hpp"

namespace isim::flight {
namespace {

std::vector<std::vector<std::string>> ParseCsv(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> row;
    std::istringstream l(line);
    for (std::string f; std::getline(l, f, ',');) row.push_back(f);
    rows.push_back(row);
  }
  return rows;
}

struct Counts {
  int rows = 0, valid = 0, coasted = 0, coasted_invalid = 0;
};

Counts FlyAndCount(double dropout, bool tracker, std::vector<std::vector<std::string>>* csv) {
  scenarios::Scenario s =
      scenarios::LoadScenario(std::string(ISIM_SOURCE_DIR) + "/scenarios/paper_balloon_15ms.yaml");
  s.sensor.oracle.dropout_probability = dropout;
  s.sensor.tracker.enabled = tracker;
  PolicyTrace trace;
  FlyRecord rec;
  rec.policy_trace = &trace;
  FlyScenario(s, 3, rec);
  *csv = ParseCsv(PolicyTraceCsv(trace, tracker));
  Counts c;
  for (const PolicyTraceEntry& e : trace) {
    ++c.rows;
    c.valid += e.obs.target_valid;
    c.coasted += e.coasted;
    c.coasted_invalid += e.coasted && !e.obs.target_valid;
  }
  return c;
}

TEST(PolicyTraceCsv, WithoutTheTrackerTheColumnsAreUnchanged) {
  std::vector<std::vector<std::string>> csv;
  const Counts c = FlyAndCount(0.3, false, &csv);
  ASSERT_EQ(csv.size(), static_cast<size_t>(c.rows) + 1);
  EXPECT_EQ(csv[0].size(), 25u);
  EXPECT_EQ(csv[0].back(), "c_z_true_m");
  EXPECT_EQ(c.coasted, 0);
  for (size_t i = 1; i < csv.size(); ++i) ASSERT_EQ(csv[i].size(), 25u) << i;
}

TEST(PolicyTraceCsv, TargetCoastedMarksTheTrackersPredictions) {
  std::vector<std::vector<std::string>> csv;
  const Counts none = FlyAndCount(0.0, true, &csv);
  ASSERT_GT(none.valid, 100);
  EXPECT_EQ(none.coasted, 0) << "no dropouts, nothing to coast through";

  const Counts c = FlyAndCount(0.3, true, &csv);
  ASSERT_EQ(csv.size(), static_cast<size_t>(c.rows) + 1);
  ASSERT_EQ(csv[0].size(), 26u);
  EXPECT_EQ(csv[0].back(), "target_coasted");
  int coasted_in_csv = 0;
  for (size_t i = 1; i < csv.size(); ++i) {
    ASSERT_EQ(csv[i].size(), 26u) << i;
    ASSERT_TRUE(csv[i][25] == "0" || csv[i][25] == "1") << i;
    coasted_in_csv += csv[i][25] == "1";
    if (csv[i][25] == "1") {
      EXPECT_EQ(csv[i][1], "1") << "a coasted report is a report, row " << i;
    }
  }
  EXPECT_EQ(coasted_in_csv, c.coasted);
  EXPECT_EQ(c.coasted_invalid, 0);
  // Policy ticks repeat camera frames, so the share is over rows; each frame drops with p = 0.3.
  const double share = static_cast<double>(c.coasted) / c.valid;
  EXPECT_GT(share, 0.15) << c.coasted << " of " << c.valid;
  EXPECT_LT(share, 0.45) << c.coasted << " of " << c.valid;
}

}  // namespace
}  // namespace isim::flight
