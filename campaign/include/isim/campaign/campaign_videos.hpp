// The videos of a finished campaign: its best, median and worst runs by miss distance, re-flown
// (each run depends on (seed, index) only, so the re-flight is the recorded run — checked
// against runs.csv) and rendered to DIR/videos/run_NNNNN_<label>.mp4 (onboard, HUD) and
// run_NNNNN_<label>_chase.mp4, listed in DIR/videos/index.json:
//   {"videos": [{"label", "run", "miss_distance_m", "onboard", "chase", "fps", "frames",
//                "width", "height", "chase_width", "chase_height"}]}   (paths relative to DIR)
#pragma once

#include <string>

#include "isim/flight/run_video.hpp"

namespace isim::campaign {

struct CampaignVideoOptions {
  std::string scenario_path;
  std::string out_dir;
  int runs_override = 0;  // as given to the batch (it decides each run's cell)
  int count = 3;          // 1: median; 2: best, worst; 3: best, median, worst
  flight::VideoOptions video;
};

// The checks that need no campaign results (count, policy, a GL back-end): before the batch, so
// a bad --videos fails before hours of runs. Throws InputError.
void CheckCampaignVideos(const CampaignVideoOptions& options);

// Returns the number of runs rendered. Throws InputError if DIR/runs.csv is missing or has no
// measured run; std::runtime_error if a re-flight does not reproduce its row.
int WriteCampaignVideos(const CampaignVideoOptions& options);

}  // namespace isim::campaign
