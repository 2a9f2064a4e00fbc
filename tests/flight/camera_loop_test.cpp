// Camera in the loop: a scripted flight past a balloon, seen by the rendered camera + detector
// and by the oracle, gives the same gimbal-coordinate track within the detector tolerance.
#include <gtest/gtest.h>

#include "isim/flight/camera_loop.hpp"
#include "isim/flight/fly.hpp"
#include "isim/scenarios/scenario_file.hpp"

namespace isim::flight {
using scenarios::LoadScenario;
using scenarios::Scenario;
namespace {

std::vector<render::SensorOutput> Track(Scenario s, const std::string& source) {
  s.sensor.source = source;
  const RunWorld world = MakeRunWorld(s, 7);
  CameraObserver cam(s, world, 7);
  sim::ScriptedCommands cmd(MakeScript(s));
  const sim::RunResult r = sim::RunClosedLoop(s.vehicle.params, s.vehicle.px4, s.MakeRunConfig(),
                                              s.MakeInitialState(), &cmd, {&cam}, nullptr);
  EXPECT_EQ(r.termination, sim::TerminationReason::kCompleted) << r.message;
  return cam.track();
}

TEST(CameraLoop, RenderedTrackMatchesOracleInGimbalCoordinates) {
  const Scenario s = LoadScenario(std::string(ISIM_SOURCE_DIR) + "/scenarios/camera_flyby.yaml");
  const auto rendered = Track(s, "render"), oracle = Track(s, "oracle");
  ASSERT_EQ(rendered.size(), oracle.size());
  ASSERT_EQ(rendered.size(), 81u);  // 10 Hz over 8 s, both ends
  int compared = 0;
  double worst = 0;
  for (std::size_t i = 0; i < rendered.size(); ++i) {
    const auto& a = rendered[i];
    const auto& b = oracle[i];
    ASSERT_EQ(a.has_frame, b.has_frame);
    EXPECT_DOUBLE_EQ(a.capture_time_s, b.capture_time_s);
    if (!b.detected) continue;
    // Compare only where the whole balloon is inside the image (near the pass it is cut by
    // the image border and a detector sees only the visible part).
    const Eigen::Vector4d bb = b.strapdown.bbox_px;
    if (bb[0] < 0 || bb[1] < 0 || bb[2] > s.camera.width_px || bb[3] > s.camera.height_px) continue;
    // Where the balloon spans >= 6 px the detector must see it, and where it does its centre
    // matches the oracle's analytic projection within 1.5 px (in gimbal pixels).
    const double diameter = b.strapdown.bbox_px[2] - b.strapdown.bbox_px[0];
    if (diameter >= 6) {
      EXPECT_TRUE(a.detected) << "frame " << i;
    }
    if (!a.detected) continue;
    const double err = (a.p_g_px - b.p_g_px).norm();
    worst = std::max(worst, err);
    EXPECT_LT(err, 1.5) << "frame " << i << " diameter " << diameter;
    ++compared;
  }
  EXPECT_GE(compared, 30) << "too few frames with the balloon in view";
  RecordProperty("worst_gimbal_px_error", std::to_string(worst));
  // The flight passes the balloon: it ends behind the vehicle, out of view.
  EXPECT_FALSE(oracle.back().detected);
}

}  // namespace
}  // namespace isim::flight
