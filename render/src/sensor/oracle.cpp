#include "isim/render/oracle.hpp"

#include <cmath>

#include "isim/base/random.hpp"

namespace isim::render {

Detection OracleDetect(const OracleConfig& config, const Intrinsics& K, const CameraPose& pose,
                       const SceneState& state, std::mt19937_64* rng) {
  Detection d;
  if (!state.target_present) return d;
  const SphereImage img = ProjectSphere(K, pose, state.p_WT_W, state.target_radius_m);
  if (!img.valid || !img.in_image) return d;
  if (2.0 * img.semi_axes_px.y() < config.min_diameter_px) return d;
  if (config.dropout_probability > 0.0) {
    if (Uniform01(rng) < config.dropout_probability) return d;
  }
  Eigen::Vector2d noise = Eigen::Vector2d::Zero();
  if (config.pixel_noise_px > 0.0) {
    noise.x() = Normal(rng, 0.0, config.pixel_noise_px);
    noise.y() = Normal(rng, 0.0, config.pixel_noise_px);
  }
  d.detected = true;
  d.centre_px = img.centre_px + noise;
  d.bbox_px = img.bbox_px + Eigen::Vector4d(noise.x(), noise.y(), noise.x(), noise.y());
  d.area_px2 = img.area_px2;
  d.confidence = 1.0;
  return d;
}

}  // namespace isim::render
