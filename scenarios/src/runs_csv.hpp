// The runs.csv format of a campaign (private to scenarios/): one header line, one row a run,
// fields separated by ',', the message quoted. Shared by the batch runner (writing, --resume)
// and the campaign summary (reading).
#pragma once

#include <string>
#include <vector>

#include "isim/scenarios/campaign.hpp"

namespace isim::scenarios {

// The exact text of a double (%.17g): reading it back gives the same bits.
std::string ExactNumber(double v);

// The header line (with '\n') of a campaign's runs.csv: fixed columns, one per vary path, message.
std::string CsvHeader(const CampaignSpec& c);

// One run's row (with '\n'); miss_minus_radii_m uses the run's own radii (they may be varied).
std::string CsvRow(const RunRecord& r);

// The fields of one line (without its '\n'), quotes removed.
std::vector<std::string> CsvSplit(const std::string& line);

}  // namespace isim::scenarios
