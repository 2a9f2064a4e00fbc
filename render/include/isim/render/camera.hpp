// Pinhole camera model of the strapdown camera and the virtual gimbal camera.
//
// Frames (docs: shared/specs/paper-notes.md):
//   W  world, north-east-down (EFCS);  B  body, forward-right-down (BCS);
//   S  strapdown camera (SCCS): x right, y down, z along the optical axis, rigidly mounted;
//   G  virtual gimbal camera (GCCS): origin at B, level (zero roll and pitch in W), heading =
//      vehicle yaw; x right, y down, z along the (horizontal) optical axis.
// The mount is given as roll/pitch/yaw in degrees (aerospace Z-Y-X order, about the body axes)
// of an FRD "mount frame" M relative to B; the camera axes follow from M by the fixed permutation
// S_x = M_y (right), S_y = M_z (down), S_z = M_x (forward). Positive mount pitch tilts the optical
// axis UP (right-hand rule about body y), so the paper's α = 15° is mount_rpy_deg = (0, 15, 0).
//
// Pixel convention (OpenCV's): pixel (i, j) has its centre at u = i, v = j; the image covers
// u ∈ [-0.5, width - 0.5), v ∈ [-0.5, height - 0.5). Normalised image coordinates
// p̄ = ((u - cx) / f, (v - cy) / f) = (x / z, y / z) in the camera frame.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "isim/base/serialize.hpp"

namespace isim::render {

struct CameraConfig {
  int width_px = 1280;                 // image width, pixels
  int height_px = 720;                 // image height, pixels
  double focal_px = 640.0;             // f_oc, focal length in pixels (square pixels)
  bool principal_point_centred = true; // true: (cx, cy) = ((width-1)/2, (height-1)/2)
  double cx_px = 639.5;                // principal point u, pixels (used when not centred)
  double cy_px = 359.5;                // principal point v, pixels (used when not centred)
  double rate_hz = 10.0;               // frame rate, Hz
  double latency_s = 0.0;              // capture-to-output latency, s
  // Mount rotation of the camera relative to the body: roll, pitch, yaw in degrees (Z-Y-X).
  Eigen::Vector3d mount_rpy_deg = Eigen::Vector3d(0.0, 15.0, 0.0);
  // Position of the camera centre in the body frame, metres (p_BS_B).
  Eigen::Vector3d mount_offset_B_m = Eigen::Vector3d::Zero();
  double near_m = 0.05;                // near clip distance of the renderer, m
  double far_m = 2000.0;               // far clip distance of the renderer, m

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("width_px", &width_px, Bounds::Closed(16, 8192));
    a->Visit("height_px", &height_px, Bounds::Closed(16, 8192));
    a->Visit("focal_px", &focal_px, Bounds::Positive());
    a->Visit("principal_point_centred", &principal_point_centred);
    a->Visit("cx_px", &cx_px, Bounds::Any());
    a->Visit("cy_px", &cy_px, Bounds::Any());
    a->Visit("rate_hz", &rate_hz, Bounds::Positive());
    a->Visit("latency_s", &latency_s, Bounds::Closed(0.0, 10.0));
    a->Visit("mount_rpy_deg", &mount_rpy_deg, Bounds::Closed(-180.0, 180.0));
    a->Visit("mount_offset_B_m", &mount_offset_B_m, Bounds::Closed(-10.0, 10.0));
    a->Visit("near_m", &near_m, Bounds::Distance());
    a->Visit("far_m", &far_m, Bounds::Distance());
  }
};

// Intrinsics resolved from a CameraConfig (principal point filled in).
struct Intrinsics {
  int width_px = 1280;
  int height_px = 720;
  double focal_px = 640.0;  // pixels
  double cx_px = 639.5;     // pixels
  double cy_px = 359.5;     // pixels
};

// Resolves the principal point. Throws InputError if the config is inconsistent
// (non-positive size or focal length, near >= far).
Intrinsics IntrinsicsOf(const CameraConfig& config);

// Checks a CameraConfig beyond the per-field bounds; throws InputError naming the field.
void ValidateCameraConfig(const CameraConfig& config);

// Pose of a camera in the world: R_WC rotates camera-frame vectors into NED; p_WC_W is the
// camera centre in NED, metres.
struct CameraPose {
  Eigen::Matrix3d R_WC = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p_WC_W = Eigen::Vector3d::Zero();
};

// Fixed permutation from a camera frame (x right, y down, z forward) to its FRD twin:
// v_FRD = kFrdFromCamera * v_cam. Its transpose maps FRD vectors to camera axes.
Eigen::Matrix3d FrdFromCamera();

// Rotation of body vectors into the strapdown camera frame's parent: R_BS (camera → body).
Eigen::Matrix3d MountRotation_BS(const CameraConfig& config);

// Strapdown camera pose from the body pose (q_WB Hamilton, rotates body vectors into NED).
CameraPose StrapdownPose(const CameraConfig& config, const Eigen::Quaterniond& q_WB,
                         const Eigen::Vector3d& p_WB_W);

// Yaw of a body attitude, radians: Z-Y-X Euler yaw, atan2(R10, R00).
double YawOf(const Eigen::Matrix3d& R_WB);

// Virtual gimbal camera pose: body origin, level, heading = vehicle yaw.
CameraPose GimbalPose(const Eigen::Quaterniond& q_WB, const Eigen::Vector3d& p_WB_W);

// Result of projecting one world point.
struct PointProjection {
  bool in_front = false;  // depth > 0
  bool in_image = false;  // pixel inside [-0.5, w-0.5) x [-0.5, h-0.5) (only if in_front)
  bool visible() const { return in_front && in_image; }
  Eigen::Vector3d p_C_m = Eigen::Vector3d::Zero();  // point in the camera frame, m
  double depth_m = 0.0;                              // z in the camera frame, m
  Eigen::Vector2d p_bar = Eigen::Vector2d::Zero();   // normalised (x/z, y/z); valid if in_front
  Eigen::Vector2d pixel_px = Eigen::Vector2d::Zero();// (u, v), pixels; valid if in_front
};

PointProjection ProjectPoint(const Intrinsics& K, const CameraPose& pose,
                             const Eigen::Vector3d& p_W);

// Pixel <-> normalised image coordinates.
Eigen::Vector2d PixelToNormalised(const Intrinsics& K, const Eigen::Vector2d& pixel_px);
Eigen::Vector2d NormalisedToPixel(const Intrinsics& K, const Eigen::Vector2d& p_bar);
bool InsideImage(const Intrinsics& K, const Eigen::Vector2d& pixel_px);
// Where a direction seen at pixel_px by a camera is seen by the same camera turned about its
// centre: R_21 rotates vectors of the first orientation's frame into the second's. False (and
// *out untouched) when the direction is not at least 5 degrees in front of the second camera's
// image plane.
bool RotatedPixel(const Intrinsics& K, const Eigen::Matrix3d& R_21, const Eigen::Vector2d& pixel_px,
                  Eigen::Vector2d* out_px);

// Exact image of a sphere: the tangent cone from the camera centre cut by the image plane, an
// ellipse when the whole sphere is in front of the camera. Its centre is NOT the projection of
// the sphere centre (off-axis the ellipse is stretched radially); a blob detector measures the
// ellipse, so detector tests and the oracle use this.
struct SphereImage {
  bool valid = false;       // whole sphere in front of the camera centre (ellipse image)
  bool in_image = false;    // ellipse centre inside the image
  Eigen::Vector2d centre_px = Eigen::Vector2d::Zero();      // ellipse centre, pixels
  Eigen::Vector2d semi_axes_px = Eigen::Vector2d::Zero();   // (major, minor), pixels
  double angle_rad = 0.0;   // direction of the major axis from +u towards +v, rad
  double area_px2 = 0.0;    // π a b, pixels²
  Eigen::Vector4d bbox_px = Eigen::Vector4d::Zero();  // (u_min, v_min, u_max, v_max), pixels
  Eigen::Vector2d centre_projection_px = Eigen::Vector2d::Zero();  // sphere centre projected
  double depth_m = 0.0;     // z of the sphere centre in the camera frame, m
  double range_m = 0.0;     // distance camera centre → sphere centre, m
};

SphereImage ProjectSphere(const Intrinsics& K, const CameraPose& pose,
                          const Eigen::Vector3d& centre_W, double radius_m);

// Pixels [u0, u1) x [v0, v1), inside the image.
struct PixelRect {
  int u0 = 0, v0 = 0, u1 = 0, v1 = 0;
  bool empty() const { return u1 <= u0 || v1 <= v0; }
  long area() const { return empty() ? 0L : long(u1 - u0) * (v1 - v0); }
};

// The pixels anything inside the sphere can cover when drawn with near plane near_m: the
// ellipse image's bounding box with 2 px to spare for rasterisation, clipped to the image;
// empty if nothing of it can be seen (wholly nearer than the near plane, behind the camera or
// outside the image); the whole image if the sphere reaches the camera plane (z <= 0).
PixelRect SphereScreenBounds(const Intrinsics& K, const CameraPose& pose,
                             const Eigen::Vector3d& centre_W, double radius_m, double near_m);

// Rotation matrix from roll, pitch, yaw (radians), aerospace Z-Y-X: Rz(yaw) Ry(pitch) Rx(roll).
Eigen::Matrix3d RotationFromRpy(double roll_rad, double pitch_rad, double yaw_rad);
// Inverse of RotationFromRpy (pitch in [-π/2, π/2]).
Eigen::Vector3d RpyFromRotation(const Eigen::Matrix3d& R);

}  // namespace isim::render
