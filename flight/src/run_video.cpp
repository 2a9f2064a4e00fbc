#include "isim/flight/run_video.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <stdexcept>

#include "isim/render/hud.hpp"
#include "isim/render/renderer.hpp"
#include "isim/render/video_writer.hpp"
#include "isim/flight/camera_loop.hpp"
#include "isim/base/errors.hpp"

namespace isim::flight {

namespace {

// Vehicle position and attitude at t, interpolated between the bracketing samples.
void StateAt(const std::vector<sim::TrajectorySample>& traj, double t, Eigen::Vector3d* p,
             Eigen::Quaterniond* q, Eigen::Vector3d* v) {
  auto it = std::lower_bound(traj.begin(), traj.end(), t,
                             [](const sim::TrajectorySample& s, double x) { return s.t_s < x; });
  if (it == traj.begin() || it == traj.end()) {
    const auto& s = it == traj.end() ? traj.back() : *it;
    *p = s.state.p_W_m, *q = s.state.q_WB, *v = s.state.v_W_mps;
    return;
  }
  const auto& b = *it;
  const auto& a = *(it - 1);
  const double u = b.t_s > a.t_s ? (t - a.t_s) / (b.t_s - a.t_s) : 0.0;
  *p = (1 - u) * a.state.p_W_m + u * b.state.p_W_m;
  *v = (1 - u) * a.state.v_W_mps + u * b.state.v_W_mps;
  *q = a.state.q_WB.normalized().slerp(u, b.state.q_WB.normalized());
}

// A camera at `eye` looking at `at` (x right, y down, z forward; level horizon).
render::CameraPose LookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& at) {
  const Eigen::Vector3d z = (at - eye).normalized();
  Eigen::Vector3d x = Eigen::Vector3d::UnitZ().cross(z);
  x = x.norm() > 1e-6 ? x.normalized() : Eigen::Vector3d::UnitY();
  render::CameraPose pose;
  pose.R_WC.col(0) = x;
  pose.R_WC.col(1) = z.cross(x);
  pose.R_WC.col(2) = z;
  pose.p_WC_W = eye;
  return pose;
}

// The quadrotor as markers: a dark body and four rotor discs (front pair orange).
std::vector<render::SceneMarker> VehicleMarkers(const Eigen::Vector3d& p, const Eigen::Quaterniond& q,
                                                double arm_m) {
  std::vector<render::SceneMarker> m;
  render::SceneMarker body;
  body.centre_W_m = p;
  body.half_size_m = {0.10, 0.10, 0.05};
  body.rgb = {0.15, 0.15, 0.17};
  m.push_back(body);
  const double a = arm_m / std::sqrt(2.0);
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d arm_B((i < 2 ? 1 : -1) * a, (i % 2 ? 1 : -1) * a, -0.03);
    render::SceneMarker rotor;
    rotor.shape = render::SceneMarker::Shape::kDisc;
    rotor.centre_W_m = p + q * arm_B;
    rotor.half_size_m = {0.11, 0.11, 0.012};
    rotor.rgb = i < 2 ? Eigen::Vector3d(0.95, 0.55, 0.10) : Eigen::Vector3d(0.75, 0.75, 0.78);
    m.push_back(rotor);
  }
  return m;
}

}  // namespace

std::string ChasePathFor(const std::string& onboard_mp4) {
  const std::filesystem::path p(onboard_mp4);
  return (p.parent_path() / (p.stem().string() + "_chase.mp4")).string();
}

VideoResult WriteRunVideos(const Scenario& s, std::uint64_t seed,
                           const std::vector<sim::TrajectorySample>& trajectory, const PolicyTrace& trace,
                           const std::vector<render::SensorOutput>& camera_track,
                           const std::string& onboard_mp4, const std::string& chase_mp4,
                           const VideoOptions& o) {
  if (trajectory.empty()) throw std::runtime_error(onboard_mp4 + ": the run recorded no trajectory");
  render::RenderConfig rc = s.sensor.render;
  if (!o.backend.empty()) rc.backend = o.backend;
  if (rc.backend == "null")
    throw InputError("sensor.render.backend: null cannot draw videos; use auto, egl or osmesa");
  // The frames: every camera capture the run saw, with the detection of that frame.
  std::map<long, const render::SensorOutput*> frames;
  for (const auto& out : camera_track)
    if (out.has_frame && !frames.count(out.frame_index)) frames[out.frame_index] = &out;
  if (frames.empty()) throw std::runtime_error(onboard_mp4 + ": the run captured no camera frames");

  const RunWorld world = MakeRunWorld(s, seed);
  auto onboard = render::CreateRenderer(rc, s.camera, s.scene);
  render::CameraConfig chase_cam = s.camera;
  chase_cam.width_px = o.chase_width_px;
  chase_cam.height_px = o.chase_height_px;
  chase_cam.focal_px = o.chase_focal_px;
  chase_cam.principal_point_centred = true;
  auto chase = render::CreateRenderer(rc, chase_cam, s.scene);
  const render::Intrinsics K = render::IntrinsicsOf(s.camera);

  VideoResult res;
  res.fps = o.playback_fps > 0 ? o.playback_fps : s.camera.rate_hz;
  res.width_px = s.camera.width_px, res.height_px = s.camera.height_px;
  res.chase_width_px = chase_cam.width_px, res.chase_height_px = chase_cam.height_px;
  render::Mp4Writer w_on(onboard_mp4, res.fps, {res.width_px, res.height_px});
  render::Mp4Writer w_ch(chase_mp4, res.fps, {res.chase_width_px, res.chase_height_px});
  cv::Mat img_on, img_ch;
  Eigen::Vector3d heading_prev = Eigen::Vector3d::UnitX();
  for (const auto& [k, out] : frames) {
    const double t = out->capture_time_s;
    Eigen::Vector3d p, v;
    Eigen::Quaterniond q;
    StateAt(trajectory, t, &p, &q, &v);
    render::SceneState st;
    st.target_present = s.target.present;
    st.p_WT_W = world.target.Position(t);
    st.target_radius_m = s.target.radius_m;
    st.t_s = t;
    onboard->Render(st, render::StrapdownPose(s.camera, q, p), &img_on);

    render::HudInfo hud;
    hud.t_s = t;
    hud.title = o.title.empty() ? s.name : o.title;
    hud.detected = out->detected;
    hud.p_bar_g = out->p_bar_g;
    hud.speed_mps = v.norm();
    hud.distance_m = s.target.present ? (st.p_WT_W - p).norm() : 0.0;
    auto it = std::upper_bound(trace.begin(), trace.end(), t,
                               [](double x, const PolicyTraceEntry& e) { return x < e.obs.t_s; });
    if (it != trace.begin()) {
      hud.has_command = true;
      hud.cmd_v_G_mps = (it - 1)->act.v_G_mps;
      hud.cmd_yaw_rate_radps = (it - 1)->act.yaw_rate_radps;
    }
    render::DrawOnboardHud(&img_on, out->strapdown, K, hud);
    w_on.Write(img_on);

    // Chase: behind the horizontal direction of travel (the heading when slow), smoothed.
    Eigen::Vector3d h(v.x(), v.y(), 0.0);
    if (h.norm() < 1.0) {
      const Eigen::Vector3d fwd = q * Eigen::Vector3d::UnitX();
      h = Eigen::Vector3d(fwd.x(), fwd.y(), 0.0);
    }
    h = (0.6 * h.normalized() + 0.4 * heading_prev).normalized();
    heading_prev = h;
    st.markers = VehicleMarkers(p, q, s.vehicle.params.arm_m);
    chase->Render(st, LookAt(p - o.chase_back_m * h + Eigen::Vector3d(0, 0, -o.chase_up_m), p + 4.0 * h), &img_ch);
    render::DrawChaseHud(&img_ch, hud);
    w_ch.Write(img_ch);
  }
  w_on.Close();
  w_ch.Close();
  res.frames = w_on.frames();
  return res;
}

}  // namespace isim::flight
