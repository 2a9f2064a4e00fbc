// Fuzz target: a campaign's runs.csv text through its two readers: ParseResumeRows (what
// `batch --resume` keeps of an interrupted campaign) and ParseRunsCsv (the table the summary
// and the videos read). The input is the file's text; the expected header is its own first line
// (a resume of the same campaign: the row checks run) or a real campaign's header (another
// campaign's file: refused), for a few campaign sizes.
//
// Bad input must end in isim::InputError; any other exception escaping (std::out_of_range from
// a run index, ...), a crash, a sanitizer report or a broken property below is a bug.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <set>
#include <string>

#include "fuzz_check.hpp"
#include "isim/base/errors.hpp"
#include "runs_csv.hpp"

namespace {

namespace ca = isim::campaign;

const std::string kPath = "fuzz/runs.csv";

// The header of a campaign varying `paths` (what `batch` writes and expects).
std::string HeaderFor(const std::vector<std::string>& paths) {
  isim::scenarios::CampaignSpec c;
  for (const auto& p : paths) c.vary.push_back({p, "uniform", {0.0, 1.0}});
  return ca::CsvHeader(c);
}

// What the campaign summary (campaign_summary.cpp) and the videos (campaign_videos.cpp) do with
// the rows of the runs.csv a resumed campaign ends with: the kept rows must read back so
// (std::stoi / std::stod throwing here is a crash of `batch --resume` at its end). The cell
// column, which the summary once read too, must still be a whole number.
void ReadLikeTheSummary(const ca::RunsTable& t) {
  auto column = [&](const char* name) -> long {
    const auto it = std::find(t.columns.begin(), t.columns.end(), name);
    return it == t.columns.end() ? -1 : it - t.columns.begin();
  };
  const long c_cell = column("cell"), c_run = column("run");
  for (const auto& row : t.rows) {
    if (c_cell >= 0) (void)std::stoi(row[static_cast<std::size_t>(c_cell)]);
    if (c_run >= 0) (void)std::stoi(row[static_cast<std::size_t>(c_run)]);
    for (const char* name : {"miss_distance_m", "impact_h_m", "impact_v_m", "time_to_closest_s", "speed_at_closest_mps"}) {
      const long c = column(name);
      if (c >= 0 && !row[static_cast<std::size_t>(c)].empty()) (void)std::stod(row[static_cast<std::size_t>(c)]);
    }
  }
}

void Resume(const std::string& text, const std::string& header, int total) {
  ca::ResumeRows r;
  try {
    r = ca::ParseResumeRows(text, header, total, kPath);
  } catch (const isim::InputError&) {
    return;
  }
  ISIM_FUZZ_REQUIRE(r.done.size() == static_cast<std::size_t>(std::max(total, 0)), "done has one entry per run");
  ISIM_FUZZ_REQUIRE(r.kept.compare(0, header.size(), header) == 0, "kept text starts with the header");
  // The kept rows are the file's rows from its second line on, unchanged (the header line may
  // lack its newline in a file that has nothing else).
  const std::size_t first_row = std::min(text.find('\n'), text.size() - 1) + 1;
  ISIM_FUZZ_REQUIRE(text.compare(first_row, r.kept.size() - header.size(), r.kept, header.size()) == 0,
                    "kept rows are the file's first rows");
  const auto n_done = static_cast<std::size_t>(std::count(r.done.begin(), r.done.end(), 1));
  ISIM_FUZZ_REQUIRE(n_done == static_cast<std::size_t>(std::count(r.kept.begin(), r.kept.end(), '\n')) - 1,
                    "one kept row per run marked done");
  // The kept file, read as a table, has exactly those runs, each once.
  const ca::RunsTable t = ca::ParseRunsCsv(r.kept, kPath);
  ISIM_FUZZ_REQUIRE(t.rows.size() == n_done, "every kept row is a table row");
  std::set<int> runs;
  for (const auto& row : t.rows) {
    const int idx = std::stoi(row.at(0));  // the run column; kept rows have a checked index
    ISIM_FUZZ_REQUIRE(idx >= 0 && idx < total && r.done[static_cast<std::size_t>(idx)] && runs.insert(idx).second,
                      "a kept row's run index is done and unique");
  }
  ReadLikeTheSummary(t);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const std::string own = text.substr(0, text.find('\n')) + "\n";
  static const std::string kPlain = HeaderFor({});
  static const std::string kSwept = HeaderFor({"target.position_ned_m[1]", "camera.latency_s"});
  // Campaign sizes: none, one run, a few, more than a hand-cut file has rows. (A campaign of
  // 10^7 runs only makes `done` longer; its 10 MB per input would slow the fuzzer a hundredfold.)
  for (const int total : {0, 1, 5, 1000}) Resume(text, own, total);
  Resume(text, kPlain, 5);
  Resume(text, kSwept, 5);

  try {
    const ca::RunsTable t = ca::ParseRunsCsv(text, kPath);
    ISIM_FUZZ_REQUIRE(!t.columns.empty(), "a table has at least one column");
    for (const auto& row : t.rows) ISIM_FUZZ_REQUIRE(row.size() == t.columns.size(), "rows have the header's width");
    for (const char* name : {"run", "miss_distance_m", "cell"}) {
      try {
        (void)t.Column(name);
      } catch (const isim::InputError&) {
      }
    }
  } catch (const isim::InputError&) {
  }
  return 0;
}
