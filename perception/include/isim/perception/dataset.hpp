// Labelled synthetic datasets of onboard frames (`interceptsim dataset`), for training and
// measuring balloon detectors.
//
// Frame k is a pure function of (scenario, seed, k): its generator is seeded from (seed, k), its
// target position is the k-th run of the scenario's campaign distributions (reseeded with seed),
// and the rest comes from the scenario's `dataset:` section (scenarios/dataset_config.hpp):
//   - the camera on a line of sight to the balloon within approach_cone_deg of the approach
//     direction (initial position → target), at a log-uniform distance, above the ground;
//   - its attitude chosen so the balloon's centre lands at a uniform point of the image grown by
//     image_margin a side (so some balloons are cut by the border), rolled by up to roll_deg; in
//     empty_fraction of the frames the camera looks away (no balloon in view);
//   - the vehicle flying towards the balloon at a uniform speed with normal body rates (what the
//     camera effects' motion blur and rolling shutter use);
//   - the scene randomised: sun, ambient light, sky and ground colours, ground pattern, balloon
//     radius, hue and shade, distractors placed in view (poles, trees, balls; some reddish) and,
//     with occluder_probability, a pole across the line of sight;
//   - sensor noise with a random exposure gain and read noise (dataset.noise), on top of the
//     scenario's own sensor.effects.
// Labels come from the exact projection with occlusion (render/labels.hpp). The summary counts
// the frames as `interceptsim detection` does (frame_counts.hpp): labelled, left out (balloon
// showing below the label threshold: cut by the border or hidden), no balloon visible.
//
// Output folder:
//   images/{train,val}/NNNNNN.png   8-bit colour frames, the scenario camera's size
//   labels/{train,val}/NNNNNN.txt   YOLO: "0 cx cy w h" normalised by the image size (pixel
//                                   edges: a box from u_min to u_max in camera.hpp's convention
//                                   covers [u_min + 0.5, u_max + 0.5] of [0, W]); empty: none
//   annotations_{train,val}.json    COCO (bbox [x, y, w, h] in the same [0, W] x [0, H] frame,
//                                   category 1 "balloon")
//   frames.csv                      one row per frame: split, distance, fractions, box, scene
//   dataset.yaml                    YOLO-style index (path, train, val, nc, names)
//   contact_sheet.png               the first frames with their boxes and captions
//                                   (contact_sheet.hpp)
//   scenario.resolved.yaml          the scenario the frames came from
// The folder is written as DIR.partial-PID and renamed to DIR when complete: DIR either does
// not exist or holds a whole dataset.
#pragma once

#include <cstdint>
#include <string>

#include "isim/perception/frame_counts.hpp"
#include "isim/render/camera_effects.hpp"
#include "isim/render/labels.hpp"
#include "isim/render/sensor.hpp"
#include "isim/scenarios/campaign_spec.hpp"
#include "isim/scenarios/scenario.hpp"

namespace isim::perception {

// Everything one frame is drawn from.
struct DatasetFrameSpec {
  int index = 0;
  bool val = false;                   // in the validation split
  bool balloon_in_view = true;        // false: the camera was turned away on purpose
  render::SceneConfig scene;          // randomised scene
  render::WorldSample world;          // vehicle pose and velocities, target, at the capture
  render::CameraEffectsConfig effects;// the scenario's effects, plus the frame's noise
  std::uint64_t noise_seed = 0;       // the generator of the frame's noise
  double exposure_gain = 1.0;         // the noise gain drawn (1 without dataset.noise)
  double read_noise_e = 0.0;          // electrons
  int occluder = -1;                  // index in scene.distractors of the pole placed across
                                      // the line of sight, -1 none
};

// Frame `index` of `frames`. Throws InputError for a scenario without a target.
DatasetFrameSpec SampleDatasetFrame(const scenarios::Scenario& base,
                                    const scenarios::CampaignSpec& campaign, std::uint64_t seed,
                                    int index, int frames);

struct DatasetOptions {
  std::string scenario_path;
  std::string out_dir;
  int frames = 1000;
  std::uint64_t seed = 1;
  int jobs = 1;             // rendering threads (each its own renderer)
  std::string backend;      // overrides sensor.render.backend when set
  bool progress = true;     // progress on stderr
  bool clean = false;       // no camera effects and no dataset noise (the same frames otherwise)
};

struct DatasetSummary {
  int frames = 0, train = 0, val = 0;
  int labelled = 0;          // frames with a labelled balloon (= all.labelled)
  // What the frames show of their balloon (frame_counts.hpp), all of them and split by split:
  // the counts `interceptsim detection --split all|train|val` reports on the folder.
  FrameCounts all, train_frames, val_frames;
  double seconds = 0.0;      // wall time
};

// Renders and writes the dataset. Throws InputError for bad input (the scenario, an existing
// DIR, frames < 1, a "null" back-end) before anything is written, std::runtime_error on a
// rendering or write failure (the partial folder is removed).
DatasetSummary WriteDataset(const DatasetOptions& options);

}  // namespace isim::perception
