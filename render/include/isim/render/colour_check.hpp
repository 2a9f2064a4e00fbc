// A colour check on a detector's boxes (sensor.detector.colour_check): keep a box only when the
// colour it adds to its surroundings is red. The learned detector answers "balloon-shaped blob";
// far out, a yellow or blue balloon is one too, and a plain colour threshold on the pixels fails
// there because haze and anti-aliasing wash the red balloon into the sky (pixels of a 2 px
// balloon at 150 m are sky-blue). The difference to the background is what the balloon adds:
// haze and partial coverage scale it, which leaves its hue unchanged.
//
//   d = mean of the box's pixels (at least the 3x3 around its centre) - per-channel median of a
//       ring of ring_px pixels around the box (outside the box grown by 1 px, for anti-aliasing);
//   hue(d) = the HSV hue formula applied to d's (R, G, B), a vector that may be negative: the
//       hue of the colour that, added to the background, gives the box. Mapped to (-180, 180],
//       0 = red. A box whose d has less than one grey level of chroma has no hue.
//   kept iff the hue is defined and min_hue_deg <= hue(d) <= max_hue_deg.
//
// The range is lopsided because what is behind the balloon tints its contrast: red against the
// sky gives about -10 to +30 degrees (the sky's blue, subtracted, pulls it to orange), against
// grass -20 to -50 (the grass's green, subtracted, pulls it to magenta). On the new world's
// held-out frames (600, seed 1001) [-60, 30] holds the labelled balloon's contrast in 95-99 % of
// each distance band out to 120 m. Rejected: yellow balloons against the sky (about 43, as the
// benchmark's), blue ones (about -130); grey or black against the blue sky is about 29 and passes.
#pragma once

#include <memory>
#include <optional>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "isim/base/serialize.hpp"

namespace isim::render {

class TargetDetector;

struct ColourCheckConfig {
  bool enabled = false;        // off: every box the detector finds is kept
  double min_hue_deg = -60.0;  // the contrast's hue range kept, degrees (0 = red)
  double max_hue_deg = 30.0;
  int ring_px = 3;             // width of the background ring around the box, pixels

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("enabled", &enabled);
    a->Visit("min_hue_deg", &min_hue_deg, Bounds::Closed(-180.0, 0.0));
    a->Visit("max_hue_deg", &max_hue_deg, Bounds::Closed(0.0, 180.0));
    a->Visit("ring_px", &ring_px, Bounds::Closed(1, 64));
  }
};

// The hue of the box's contrast to its ring in (-180, 180] degrees, 0 = red, 120 = green,
// -120 = blue; empty when the contrast has no chroma or the box or ring has no pixel in the
// image. bgr_or_bgra: CV_8UC3 or CV_8UC4 (InvariantError otherwise); box in continuous pixel
// coordinates (detection.hpp).
std::optional<double> ContrastHueDeg(const cv::Mat& bgr_or_bgra, const Eigen::Vector4d& box_px,
                                     int ring_px);

// `detector` with its boxes checked: Detect reports the best box that passes (not detected when
// none does), DetectAll the ones that pass, in order.
std::unique_ptr<TargetDetector> WithColourCheck(std::unique_ptr<TargetDetector> detector,
                                                const ColourCheckConfig& config);

}  // namespace isim::render
