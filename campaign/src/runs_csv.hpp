// The runs.csv format of a campaign (private to campaign/): one header line, one row a run,
// fields separated by ',', the message quoted. Shared by the batch runner (writing, --resume)
// and the campaign summary (reading).
#pragma once

#include <string>
#include <vector>

#include "isim/base/format.hpp"
#include "isim/campaign/run_one.hpp"

namespace isim::campaign {

// The header line (with '\n') of a campaign's runs.csv: fixed columns, one per vary path, message.
std::string CsvHeader(const CampaignSpec& c);

// One run's row (with '\n'); miss_minus_radii_m uses the run's own radii (they may be varied).
std::string CsvRow(const RunRecord& r);

// The fields of one line (without its '\n'), quotes removed.
std::vector<std::string> CsvSplit(const std::string& line);

// A runs.csv read back: the header's columns and the rows with as many fields (others skipped).
struct RunsTable {
  std::string path;
  std::vector<std::string> columns;
  std::vector<std::vector<std::string>> rows;
  // Index of column `name`; throws InputError naming the file if there is none.
  std::size_t Column(const std::string& name) const;
};
// Throws InputError naming the file if it cannot be read or is empty.
RunsTable ReadRunsCsv(const std::string& path);
// The same from the file's text; `path` names it in errors.
RunsTable ParseRunsCsv(const std::string& text, const std::string& path);

// What --resume keeps of a previous runs.csv: its complete rows, in file order, up to the first
// row that is cut (no newline), damaged (another field count, a bad or out-of-range run index, a
// field that does not read back as CsvRow writes it) or a repeat of an earlier run; that row and
// all after it are redone.
struct ResumeRows {
  std::string kept;        // header + the kept rows
  std::vector<char> done;  // done[i]: run i has a kept row (size `total`)
};
// Throws InputError naming `path` if the header is not `header` (another campaign's columns).
ResumeRows ParseResumeRows(const std::string& text, const std::string& header, int total, const std::string& path);

}  // namespace isim::campaign
