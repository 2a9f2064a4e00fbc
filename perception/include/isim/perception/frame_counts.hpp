// What a dataset frame shows of its balloon: the one definition by which `interceptsim dataset`
// summarises the frames it wrote and `interceptsim detection` leaves frames out of its scores,
// and the one wording both print.
//
// From the frame's label (render/labels.hpp; frames.csv holds the same fields):
//   labelled         at least dataset.min_visible_fraction of the balloon's disc shows;
//   left out         some of it shows (visible_fraction > 0) but less than that threshold: no
//                    label, and `detection` counts a detection there neither right nor wrong;
//                    cut by the border when the border takes more of it than occluders hide
//                    (in_image_fraction <= unoccluded_fraction), hidden otherwise (behind a
//                    distractor or the ground);
//   no balloon visible  nothing of it shows: out of view (the camera turned away, the balloon
//                    beside or behind it) or wholly hidden; a detection there is false.
#pragma once

#include <string>

namespace isim::perception {

enum class BalloonView { kLabelled, kCutByBorder, kHidden, kNone };

BalloonView ClassifyBalloonView(bool labelled, double visible_fraction, double in_image_fraction,
                                double unoccluded_fraction);

struct FrameCounts {
  int frames = 0;
  int labelled = 0;
  int cut_by_border = 0, hidden = 0;  // left out
  int none = 0;                       // no balloon visible
  int left_out() const { return cut_by_border + hidden; }
  void Add(BalloonView v);
};

// "<split>: F frames, L with a labelled balloon, O left out (balloon showing below the label
// threshold: C cut by the border, H hidden), N with no balloon visible" ("1 frame" for one).
std::string DescribeFrames(const std::string& split, const FrameCounts& c);

}  // namespace isim::perception
