// What the renderer draws: a static scene description (from the scenario) and the moving part.
// Colours are display RGB in [0, 1] (written to the image as they are); positions NED metres.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "isim/base/serialize.hpp"

namespace isim::render {

// The "terrain" ground pattern: grass, soil, gravel and a winding path blended by tiling
// value-noise textures made from `seed` (mip-mapped, sampled in world metres at three scales so
// the detail holds close up and fades without aliasing far away), lit by the sun through a
// noise bump map. Shading only: the ground stays the plane at ground_down_m (labels, collision).
struct TerrainConfig {
  int seed = 1;                   // noise texture seed
  double bump = 0.5;              // strength of the shading relief, 0 (flat) .. 1
  double path_width_m = 2.5;      // width of the path (0: no path), m
  Eigen::Vector3d soil_rgb = Eigen::Vector3d(0.36, 0.28, 0.19);
  Eigen::Vector3d gravel_rgb = Eigen::Vector3d(0.52, 0.50, 0.46);
  Eigen::Vector3d path_rgb = Eigen::Vector3d(0.58, 0.50, 0.38);

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("seed", &seed, Bounds::Closed(0.0, 2147483647.0));
    a->Visit("bump", &bump, Bounds::Closed(0.0, 1.0));
    a->Visit("path_width_m", &path_width_m, Bounds::Closed(0.0, 100.0));
    a->Visit("soil_rgb", &soil_rgb, Bounds::Closed(0.0, 1.0));
    a->Visit("gravel_rgb", &gravel_rgb, Bounds::Closed(0.0, 1.0));
    a->Visit("path_rgb", &path_rgb, Bounds::Closed(0.0, 1.0));
  }
};

struct GroundConfig {
  // "field": mown stripes and grid lines; "plain": flat grass with fog only (about 1 ms less
  // CPU per 1280x720 frame on llvmpipe, for throughput runs); "terrain": see TerrainConfig.
  std::string pattern = "field";
  double ground_down_m = 0.0;     // NED down coordinate of the ground plane, m
  double grid_spacing_m = 10.0;   // spacing of the painted grid lines, m
  double line_width_m = 0.12;     // width of a grid line, m
  double stripe_width_m = 5.0;    // width of the mown stripes (period 2x), m
  Eigen::Vector3d grass_rgb = Eigen::Vector3d(0.24, 0.46, 0.16);
  Eigen::Vector3d grass_alt_rgb = Eigen::Vector3d(0.30, 0.54, 0.20);  // alternate stripes
  Eigen::Vector3d line_rgb = Eigen::Vector3d(0.85, 0.87, 0.80);
  TerrainConfig terrain;          // used by pattern "terrain"

  template <class Archive>
  void Serialize(Archive* a) {
    a->VisitChoice("pattern", &pattern, {"field", "plain", "terrain"});
    a->Visit("ground_down_m", &ground_down_m, Bounds::Closed(-1e4, 1e4));
    a->Visit("grid_spacing_m", &grid_spacing_m, Bounds::Closed(0.5, 1000.0));
    a->Visit("line_width_m", &line_width_m, Bounds::Closed(0.0, 10.0));
    a->Visit("stripe_width_m", &stripe_width_m, Bounds::Closed(0.25, 1000.0));
    a->Visit("grass_rgb", &grass_rgb, Bounds::Closed(0.0, 1.0));
    a->Visit("grass_alt_rgb", &grass_alt_rgb, Bounds::Closed(0.0, 1.0));
    a->Visit("line_rgb", &line_rgb, Bounds::Closed(0.0, 1.0));
    a->Visit("terrain", &terrain);
  }
};

// model "gradient": horizon_rgb to zenith_rgb; "daylight": the Preetham et al. (1999) analytic
// sky (Perez luminance distribution for `turbidity`) with the sun's disc and, with
// cloud_cover > 0, a noise cloud layer; objects are then lit by a sun whose colour follows its
// elevation, and the fog and haze fade to the sky's horizon colour in the view's azimuth.
// haze_per_m > 0 adds exponential atmospheric perspective, 1 - exp(-haze_per_m * distance),
// on top of the linear fog (any model).
struct SkyConfig {
  std::string model = "gradient";
  double turbidity = 3.0;         // daylight: atmospheric turbidity, 1.7 (clear) .. 10 (hazy)
  double cloud_cover = 0.0;       // daylight: fraction of the sky under cloud, 0..1
  double haze_per_m = 0.0;        // extinction of the haze, 1/m (0: off)
  Eigen::Vector3d zenith_rgb = Eigen::Vector3d(0.25, 0.45, 0.80);
  Eigen::Vector3d horizon_rgb = Eigen::Vector3d(0.75, 0.84, 0.92);
  double fog_start_m = 250.0;     // ground/objects fade to the horizon colour from here, m
  double fog_end_m = 1500.0;      // fully faded, m
  double sun_elevation_deg = 50.0;
  double sun_azimuth_deg = 135.0; // from north towards east, degrees
  double ambient = 0.45;          // ambient light fraction, 0..1

  template <class Archive>
  void Serialize(Archive* a) {
    a->VisitChoice("model", &model, {"gradient", "daylight"});
    a->Visit("turbidity", &turbidity, Bounds::Closed(1.7, 10.0));
    a->Visit("cloud_cover", &cloud_cover, Bounds::Closed(0.0, 1.0));
    a->Visit("haze_per_m", &haze_per_m, Bounds::Closed(0.0, 1.0));
    a->Visit("zenith_rgb", &zenith_rgb, Bounds::Closed(0.0, 1.0));
    a->Visit("horizon_rgb", &horizon_rgb, Bounds::Closed(0.0, 1.0));
    a->Visit("fog_start_m", &fog_start_m, Bounds::Distance());
    a->Visit("fog_end_m", &fog_end_m, Bounds::Distance());
    a->Visit("sun_elevation_deg", &sun_elevation_deg, Bounds::Closed(-90.0, 90.0));
    a->Visit("sun_azimuth_deg", &sun_azimuth_deg, Bounds::Closed(-360.0, 360.0));
    a->Visit("ambient", &ambient, Bounds::Closed(0.0, 1.0));
  }
};

// The balloon's tether: a string of radius_m from the balloon's lowest point straight down to the
// ground, drawn with the objects' shading (it takes their shadows, casts none), ray-cast by the
// labels as an occluder. Not an obstacle: the collision check has the balloon alone.
struct TetherConfig {
  bool enabled = false;
  double radius_m = 0.004;
  Eigen::Vector3d rgb = Eigen::Vector3d(0.90, 0.90, 0.86);

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("enabled", &enabled);
    a->Visit("radius_m", &radius_m, Bounds::Closed(0.0005, 0.1));
    a->Visit("rgb", &rgb, Bounds::Closed(0.0, 1.0));
  }
};

struct BalloonLook {
  Eigen::Vector3d rgb = Eigen::Vector3d(0.86, 0.06, 0.05);
  double specular = 0.25;         // strength of the white highlight, 0..1
  TetherConfig tether;

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("rgb", &rgb, Bounds::Closed(0.0, 1.0));
    a->Visit("specular", &specular, Bounds::Closed(0.0, 1.0));
    a->Visit("tether", &tether);
  }
};

// A static object that is not the target. kind "pole": a vertical cylinder of `radius_m` and
// `height_m` in `rgb`; "tree": a trunk (radius_m, trunk_rgb) topped by a cone of
// `canopy_radius_m` in `rgb` filling the upper 70 %; "sphere": a ball of radius_m in rgb whose
// bottom is at height_m - 2 radius_m above the base; "box": an axis-aligned box of `size_m`
// (north, east, vertical extents) centred over the base, its top height_m above the base (a
// building, a roof, a vehicle, a sign board: a red one is what an HSV threshold takes for the
// balloon); "wire": a cable of radius_m hung height_m above base_W_m and above end_W_m, its middle
// sag_m below the straight line between its ends (a parabola, drawn and ray-cast as
// kWireSegments straight pieces; a power line between two poles).
struct DistractorConfig {
  std::string kind = "pole";
  Eigen::Vector3d base_W_m = Eigen::Vector3d::Zero();  // foot point, NED, m
  double height_m = 6.0;
  double radius_m = 0.15;
  double canopy_radius_m = 2.0;
  Eigen::Vector3d size_m = Eigen::Vector3d(4.0, 2.0, 1.5);  // box: N, E, vertical extents, m
  Eigen::Vector3d rgb = Eigen::Vector3d(0.6, 0.6, 0.6);
  Eigen::Vector3d trunk_rgb = Eigen::Vector3d(0.33, 0.27, 0.20);
  Eigen::Vector3d end_W_m = Eigen::Vector3d::Zero();  // wire: the other foot point, NED, m
  double sag_m = 0.5;                                  // wire: sag at mid-span, m

  template <class Archive>
  void Serialize(Archive* a) {
    a->VisitChoice("kind", &kind, {"pole", "tree", "sphere", "box", "wire"});
    a->Visit("base_W_m", &base_W_m, Bounds::Position());
    a->Visit("height_m", &height_m, Bounds{0.0, 1000.0, true, false});
    a->Visit("radius_m", &radius_m, Bounds::Size());
    a->Visit("canopy_radius_m", &canopy_radius_m, Bounds::Size());
    a->Visit("size_m", &size_m, Bounds::Size());
    a->Visit("rgb", &rgb, Bounds::Closed(0.0, 1.0));
    a->Visit("trunk_rgb", &trunk_rgb, Bounds::Closed(0.0, 1.0));
    a->Visit("end_W_m", &end_W_m, Bounds::Position());
    a->Visit("sag_m", &sag_m, Bounds::Closed(0.0, 1000.0));
  }
};

// A wire's centre line: kWireSegments + 1 points from its end over base_W_m to its end over
// end_W_m, p(s) = (1 - s) a + s b + 4 sag_m s (1 - s) down, s = k / kWireSegments.
constexpr int kWireSegments = 16;
std::vector<Eigen::Vector3d> WirePoints(const DistractorConfig& wire);

// The default distractors: two trees, a grey pole, a blue pole, a blue ball and one
// reddish-brown pole (hue ≈ 16°), all 35-90 m north of the origin and clear of the volume where
// the shipped campaigns put the balloon (35-50 m north, |east| <= 8 m): they are solid obstacles.
std::vector<DistractorConfig> DefaultDistractors();

// Sun shadows by shadow mapping: the distractors (and markers) are drawn into a depth map seen
// from the sun, covering a square of extent_m on a side that reaches ahead of the camera, and the
// ground and the distractors take only sky light where the map says the sun is hidden. The
// balloon neither casts nor receives a shadow (its pixels and labels are those without shadows).
// No shadows with the sun at or below 1 degree of elevation. Outside the square: no shadows.
struct ShadowConfig {
  bool enabled = false;
  int map_px = 2048;          // the depth map's side, texels (256..8192)
  double extent_m = 160.0;    // side of the square the map covers, m (10..2000)

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("enabled", &enabled);
    a->Visit("map_px", &map_px, Bounds::Closed(256.0, 8192.0));
    a->Visit("extent_m", &extent_m, Bounds::Closed(10.0, 2000.0));
  }
};

// Birds (none by default): `count` dark birds gliding at constant speed on horizontal circles,
// deterministic from `seed` and the frame's time (SceneState::t_s). Bird i circles a centre drawn
// uniformly over north_m x east_m, height_m above the ground, on a radius of 5-30 m at 8-15 m/s,
// either way round. Each is a body (an ellipsoid of semi-axes 0.12, 0.12, 0.07 m) with its wings
// spread: a flat round ellipsoid of radius span_m / 2 and half-thickness 2 cm (round, so that it
// needs no heading). They hide the balloon in the labels (occluder -4); they cast no shadow and
// are not obstacles.
struct BirdsConfig {
  int count = 0;
  int seed = 1;
  std::vector<double> north_m = {20.0, 200.0};  // range of the circles' centres, NED north, m
  std::vector<double> east_m = {-60.0, 60.0};   // ... east, m
  std::vector<double> height_m = {8.0, 40.0};   // ... height above the ground, m
  double span_m = 0.9;                          // wing span, m
  Eigen::Vector3d rgb = Eigen::Vector3d(0.10, 0.09, 0.08);

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("count", &count, Bounds::Closed(0.0, 1000.0));
    a->Visit("seed", &seed, Bounds::Closed(0.0, 2147483647.0));
    a->Visit("north_m", &north_m, Bounds::Position());
    a->Visit("east_m", &east_m, Bounds::Position());
    a->Visit("height_m", &height_m, Bounds::Closed(0.5, 1000.0));
    a->Visit("span_m", &span_m, Bounds::Closed(0.1, 5.0));
    a->Visit("rgb", &rgb, Bounds::Closed(0.0, 1.0));
  }
};

struct SceneConfig {
  GroundConfig ground;
  SkyConfig sky;
  ShadowConfig shadows;
  BalloonLook balloon;
  std::vector<DistractorConfig> distractors = DefaultDistractors();
  BirdsConfig birds;
  // Samples per pixel of the off-screen framebuffer: 1 (no anti-aliasing), 2, 4 or 8; resolved
  // before the read-back. With more than one the balloon is ray-cast per sample, so its edge
  // pixels take the covered fraction of its colour.
  int msaa_samples = 1;
  // What the renderer draws of the features above, for speed (see DrawnScene): "high" all of
  // them as set; "medium" at most 2x MSAA and a 1024-texel shadow map; "low" no MSAA, no
  // shadows and no clouds. The geometry, hence every label and collision, is the same.
  std::string quality = "high";

  template <class Archive>
  void Serialize(Archive* a) {
    a->VisitChoice("quality", &quality, {"high", "medium", "low"});
    a->Visit("msaa_samples", &msaa_samples, Bounds::Closed(1.0, 8.0));
    a->Visit("ground", &ground);
    a->Visit("sky", &sky);
    a->Visit("shadows", &shadows);
    a->Visit("balloon", &balloon);
    a->Visit("distractors", &distractors);
    a->Visit("birds", &birds);
  }
};

// The scene the renderer draws for `scene.quality`: `scene` with the quality's caps applied
// (msaa_samples, shadows, sky.cloud_cover) and quality "high" (for "high": `scene` itself).
SceneConfig DrawnScene(const SceneConfig& scene);

// Throws InputError for inconsistent values (fog_end <= fog_start, canopy taller than tree...).
void ValidateSceneConfig(const SceneConfig& scene);

// A moving body drawn with the distractors' shading, axis-aligned in NED (e.g. the vehicle in
// an external chase view). The "null" back-end does not draw markers.
struct SceneMarker {
  enum class Shape { kEllipsoid, kDisc };       // disc: a vertical-axis cylinder
  Shape shape = Shape::kEllipsoid;
  Eigen::Vector3d centre_W_m = Eigen::Vector3d::Zero();  // NED, m
  Eigen::Vector3d half_size_m = Eigen::Vector3d::Constant(0.1);  // semi-axes (disc: r, r, half thickness)
  Eigen::Vector3d rgb = Eigen::Vector3d::Constant(0.2);
};

// The moving part of a frame.
struct SceneState {
  bool target_present = true;
  Eigen::Vector3d p_WT_W = Eigen::Vector3d::Zero();  // balloon centre, NED, m
  double target_radius_m = 0.15;                     // m
  std::vector<SceneMarker> markers;                  // extra bodies (none for the onboard camera)
  double t_s = 0.0;                                  // the frame's time (the birds' positions), s
};

// The birds of `scene` at time t_s, as ellipsoids: for bird i, entries 2i (body) and 2i + 1
// (wings), both centred on the bird.
std::vector<SceneMarker> BirdMarkers(const SceneConfig& scene, double t_s);

// The tether's extent for a frame, when drawn (enabled, a balloon, its bottom above the ground):
// a vertical string of radius_m at (north, east) from down top_m to down bottom_m.
struct TetherSpan {
  Eigen::Vector2d ne_m = Eigen::Vector2d::Zero();
  double top_m = 0.0, bottom_m = 0.0, radius_m = 0.0;
};
bool TetherOf(const SceneConfig& scene, const SceneState& state, TetherSpan* span);

}  // namespace isim::render
