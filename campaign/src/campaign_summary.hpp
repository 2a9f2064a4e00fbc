// The campaign summary (private to campaign/).
#pragma once

#include <string>

#include "isim/campaign/batch.hpp"

namespace isim::campaign {

// Reads every row of DIR/runs.csv (also those of a resumed campaign) and writes DIR/summary.json
// atomically: runs, hits, success rate with its 95 % Wilson interval, miss distance, CEP,
// time-to-closest and speed statistics, terminations, per-cell tables for grid sweeps.
// `radii` = target radius + vehicle collision radius (m). Throws std::runtime_error on I/O errors.
CampaignSummary WriteCampaignSummary(const std::string& out_dir, const Scenario& base, const CampaignSpec& c,
                                     double radii);

}  // namespace isim::campaign
