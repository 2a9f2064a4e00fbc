// Oracle sensor: the Detection a perfect detector would report, from the analytic sphere image,
// plus configurable noise and dropouts. Needs no GL; for fast Monte-Carlo runs and tests.
// Occlusion by distractors is not modelled.
#pragma once

#include <random>

#include "isim/render/camera.hpp"
#include "isim/render/detection.hpp"
#include "isim/render/scene.hpp"
#include "isim/base/serialize.hpp"

namespace isim::render {

struct OracleConfig {
  double pixel_noise_px = 0.0;       // σ of zero-mean Gaussian noise on u and v, pixels
  double dropout_probability = 0.0;  // chance that a visible target is not reported, 0..1
  double min_diameter_px = 2.0;      // targets imaged smaller than this are not reported, px

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("pixel_noise_px", &pixel_noise_px, Bounds::NonNegative());
    a->Visit("dropout_probability", &dropout_probability, Bounds::Closed(0.0, 1.0));
    a->Visit("min_diameter_px", &min_diameter_px, Bounds::NonNegative());
  }
};

// Reports the centre, box and area of the target's projected ellipse (ProjectSphere) when the
// whole sphere is in front of the camera, the ellipse centre is inside the image and the
// ellipse's minor diameter is at least min_diameter_px. Draws from *rng only when the target
// is visible (one uniform for the dropout if its probability > 0, two normals if noise > 0).
Detection OracleDetect(const OracleConfig& config, const Intrinsics& K, const CameraPose& pose,
                       const SceneState& state, std::mt19937_64* rng);

}  // namespace isim::render
