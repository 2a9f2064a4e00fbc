#include "isim/perception/frame_counts.hpp"

namespace isim::perception {

BalloonView ClassifyBalloonView(bool labelled, double visible_fraction, double in_image_fraction,
                                double unoccluded_fraction) {
  if (labelled) return BalloonView::kLabelled;
  if (!(visible_fraction > 0.0)) return BalloonView::kNone;
  return in_image_fraction <= unoccluded_fraction ? BalloonView::kCutByBorder : BalloonView::kHidden;
}

void FrameCounts::Add(BalloonView v) {
  ++frames;
  switch (v) {
    case BalloonView::kLabelled: ++labelled; break;
    case BalloonView::kCutByBorder: ++cut_by_border; break;
    case BalloonView::kHidden: ++hidden; break;
    case BalloonView::kNone: ++none; break;
  }
}

std::string DescribeFrames(const std::string& split, const FrameCounts& c) {
  return split + ": " + std::to_string(c.frames) + (c.frames == 1 ? " frame, " : " frames, ") + std::to_string(c.labelled) +
         " with a labelled balloon, " + std::to_string(c.left_out()) +
         " left out (balloon showing below the label threshold: " + std::to_string(c.cut_by_border) +
         " cut by the border, " + std::to_string(c.hidden) + " hidden), " + std::to_string(c.none) +
         " with no balloon visible";
}

}  // namespace isim::perception
