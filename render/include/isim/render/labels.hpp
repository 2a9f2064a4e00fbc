// Ground-truth labels of the balloon in a rendered frame: its box from the exact projection of
// the sphere (ProjectSphere, camera.hpp), with the parts outside the image and the parts hidden
// behind the scene's distractors (or the ground) taken out.
//
// The visible part is found by casting rays from the camera centre through a grid of sample
// pixels over the balloon's image: a sample counts when its ray meets the sphere, is inside the
// image when its pixel is, and is occluded when the ray meets a distractor (the renderer's
// geometry: pole and trunk cylinders of the full height, a tree's cone over the upper 70 %, a
// sphere) or the ground plane before the balloon. A fully visible balloon gets the exact ellipse
// box; one cut by the image border gets that box clipped to the image; a partly occluded one gets
// the box of its visible samples, grown by half a sample spacing. Pixel convention of camera.hpp
// (pixel i covers [i - 0.5, i + 0.5)); boxes are (u_min, v_min, u_max, v_max), pixels.
#pragma once

#include <functional>
#include <vector>

#include <Eigen/Core>

#include "isim/render/camera.hpp"
#include "isim/render/scene.hpp"

namespace isim::render {

struct TargetLabelConfig {
  int max_samples_per_axis = 48;      // sample grid over the ellipse box, at most this per axis
  double min_visible_fraction = 0.3;  // labelled when at least this much of the disc shows
};

struct TargetLabel {
  bool in_front = false;       // the whole sphere is in front of the camera (an ellipse image)
  bool labelled = false;       // visible enough to be labelled (min_visible_fraction)
  double distance_m = 0.0;     // camera centre to balloon centre, m
  Eigen::Vector4d ellipse_bbox_px = Eigen::Vector4d::Zero();  // the whole image, unclipped
  Eigen::Vector4d bbox_px = Eigen::Vector4d::Zero();          // the visible part (if labelled)
  Eigen::Vector2d centre_px = Eigen::Vector2d::Zero();        // centre of bbox_px
  double in_image_fraction = 0.0;     // of the balloon's image inside the frame
  double unoccluded_fraction = 0.0;   // of that in-image part not hidden
  double visible_fraction = 0.0;      // in the frame and not hidden (the product)
  int occluder = -1;                  // distractor hiding most samples; -2 the ground; -3 the tether; -4 a bird; -1 none
};

// Maps between the image the renderer draws (ideal pinhole pixels) and the camera's output
// pixels (e.g. a lens distortion); both empty = the identity.
struct PixelMapping {
  std::function<Eigen::Vector2d(const Eigen::Vector2d&)> ideal_to_output;
  std::function<Eigen::Vector2d(const Eigen::Vector2d&)> output_to_ideal;
  bool identity() const { return !ideal_to_output || !output_to_ideal; }
};

// The label of the balloon of `state` seen from `pose`. Throws InputError for a config with
// max_samples_per_axis < 4 or a visible fraction outside [0, 1].
TargetLabel LabelTarget(const Intrinsics& K, const CameraPose& pose, const SceneState& state,
                        const SceneConfig& scene, const TargetLabelConfig& config = {},
                        const PixelMapping& mapping = {});

// Distance along the ray origin + s dir (dir a unit vector, NED) to the first distractor or the
// ground it meets, m; +infinity if none. *which (if given) is the distractor's index, -2 for the
// ground, -1 for nothing.
double FirstSceneHit(const SceneConfig& scene, const Eigen::Vector3d& origin_W,
                     const Eigen::Vector3d& dir_W, int* which = nullptr);

}  // namespace isim::render
