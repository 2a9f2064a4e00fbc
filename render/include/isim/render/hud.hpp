// Head-up display drawn onto video frames: the onboard view's detection box, image centre and
// a text panel (time, p̄, speed, distance, commanded velocity), and the chase view's caption.
#pragma once

#include <string>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "isim/render/camera.hpp"
#include "isim/render/detection.hpp"

namespace isim::render {

struct HudInfo {
  double t_s = 0.0;
  std::string title;                 // e.g. scenario name and run label
  bool detected = false;
  Eigen::Vector2d p_bar_g = Eigen::Vector2d::Zero();  // gimbal p̄ reaching the policy
  double speed_mps = 0.0;
  double distance_m = 0.0;           // vehicle centre to target centre
  bool has_command = false;
  Eigen::Vector3d cmd_v_G_mps = Eigen::Vector3d::Zero();  // commanded gimbal-frame velocity
  double cmd_yaw_rate_radps = 0.0;
};

// Onboard frame: detection overlay (box, centre, crosshair at the principal point) and the panel.
void DrawOnboardHud(cv::Mat* bgr, const Detection& strapdown, const Intrinsics& K, const HudInfo& info);
// Chase frame: a caption with time, speed and distance.
void DrawChaseHud(cv::Mat* bgr, const HudInfo& info);

}  // namespace isim::render
