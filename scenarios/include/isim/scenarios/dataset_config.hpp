// A scenario's `dataset:` section: how `interceptsim dataset` samples labelled onboard frames
// around the scenario's interception approach (campaign/dataset.hpp draws them). Ranges are
// [lo, hi] pairs, drawn uniformly unless said otherwise; everything else of a frame comes from the
// scenario (camera, scene, the target position from the campaign's distributions, the sensor's
// camera effects).
//
//   dataset:
//     val_fraction: 0.2            # the last frames form the validation split
//     distance_m: [2, 60]          # camera to balloon, log-uniform
//     approach_cone_deg: 25        # line of sight within this of the approach direction
//     speed_mps: [0, 15]           # vehicle speed towards the balloon (motion blur, rolling shutter)
//     body_rate_sd_radps: 0.4      # body angular velocity, normal per axis
//     image_margin: 0.1            # balloon centre over the image grown by this fraction a side
//     roll_deg: 35                 # camera roll, uniform in ±roll
//     empty_fraction: 0.1          # frames with the balloon out of view (the camera turned away)
//     occluder_probability: 0.15   # a pole across the line of sight
//     distractors: [2, 8]          # distractors placed in view (count)
//     reddish_fraction: 0.3        # of them, reddish (hue within 30° of red)
//     radius_m: [0.1, 0.3]         # balloon radius
//     balloon_hue_deg: 8           # balloon hue jitter, ±degrees
//     balloon_value: [0.55, 1.0]   # balloon brightness scale (shade)
//     sun_elevation_deg: [10, 80]  # sun azimuth uniform in [0, 360)
//     ambient: [0.25, 0.7]
//     sky_jitter: 0.1              # sky and ground colours move by up to this per channel
//     noise: true                  # sensor noise on every frame, with:
//     exposure_gain: [0.6, 1.5]    #   exposure (gain) range
//     read_noise_e: [1, 12]        #   read noise range, electrons
//     min_visible_fraction: 0.3    # a balloon less visible than this is not labelled
//     box_fraction: 0              # of the distractors, boxes: a house (its roof red when
//                                  #   reddish), a vehicle or a sign board on a post
//     outdoor_fraction: 0          # frames with the outdoor scene (docs/rendering.md): terrain
//                                  #   of a random seed, the daylight sky, with:
//     turbidity: [2, 6]            #   its turbidity range
//     cloud_cover: [0, 0.6]        #   its cloud cover range
//     haze_per_m: [0, 0]           # haze range on every frame, 1/m (0: none)
//     msaa_samples: 1              # samples per pixel of every frame
//     shadow_fraction: 0           # frames with sun shadows (scene.shadows, docs/rendering.md)
//     wire_fraction: 0             # frames with a power line in view: two poles either side of
//                                  #   the line of sight, 1-3 sagging wires between them
//     tether_fraction: 0           # frames whose balloon has its tether (scene.balloon.tether)
//     birds: [0, 0]                # birds per frame (count range), circling over the approach
//     contact_sheet_frames: 24     # frames on DIR/contact_sheet.png
#pragma once

#include <vector>

#include "isim/base/serialize.hpp"

namespace isim::scenarios {

struct DatasetConfig {
  double val_fraction = 0.2;
  std::vector<double> distance_m = {2.0, 60.0};        // m, log-uniform
  double approach_cone_deg = 25.0;                     // degrees
  std::vector<double> speed_mps = {0.0, 15.0};         // m/s
  double body_rate_sd_radps = 0.4;                     // rad/s
  double image_margin = 0.1;                           // fraction of the image size
  double roll_deg = 35.0;                              // degrees
  double empty_fraction = 0.1;
  double occluder_probability = 0.15;
  std::vector<int> distractors = {2, 8};               // count
  double reddish_fraction = 0.3;
  std::vector<double> radius_m = {0.1, 0.3};           // m
  double balloon_hue_deg = 8.0;                        // degrees
  std::vector<double> balloon_value = {0.55, 1.0};
  std::vector<double> sun_elevation_deg = {10.0, 80.0};// degrees
  std::vector<double> ambient = {0.25, 0.7};
  double sky_jitter = 0.1;
  bool noise = true;
  std::vector<double> exposure_gain = {0.6, 1.5};
  std::vector<double> read_noise_e = {1.0, 12.0};      // electrons
  double min_visible_fraction = 0.3;
  int contact_sheet_frames = 24;
  // The new world's parameters: off by default (a dataset without them is drawn as before).
  double box_fraction = 0.0;
  double outdoor_fraction = 0.0;
  std::vector<double> turbidity = {2.0, 6.0};
  std::vector<double> cloud_cover = {0.0, 0.6};
  std::vector<double> haze_per_m = {0.0, 0.0};        // 1/m
  int msaa_samples = 1;
  double shadow_fraction = 0.0;
  double wire_fraction = 0.0;
  double tether_fraction = 0.0;
  std::vector<int> birds = {0, 0};                     // count

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("val_fraction", &val_fraction, Bounds::Closed(0.0, 1.0));
    a->Visit("distance_m", &distance_m, Bounds::Closed(0.3, 1000.0));
    a->Visit("approach_cone_deg", &approach_cone_deg, Bounds::Closed(0.0, 90.0));
    a->Visit("speed_mps", &speed_mps, Bounds::Closed(0.0, 50.0));
    a->Visit("body_rate_sd_radps", &body_rate_sd_radps, Bounds::Closed(0.0, 10.0));
    a->Visit("image_margin", &image_margin, Bounds::Closed(0.0, 1.0));
    a->Visit("roll_deg", &roll_deg, Bounds::Closed(0.0, 180.0));
    a->Visit("empty_fraction", &empty_fraction, Bounds::Closed(0.0, 1.0));
    a->Visit("occluder_probability", &occluder_probability, Bounds::Closed(0.0, 1.0));
    a->Visit("distractors", &distractors, Bounds::Closed(0, 64));
    a->Visit("reddish_fraction", &reddish_fraction, Bounds::Closed(0.0, 1.0));
    a->Visit("radius_m", &radius_m, Bounds::Closed(0.01, 5.0));
    a->Visit("balloon_hue_deg", &balloon_hue_deg, Bounds::Closed(0.0, 60.0));
    a->Visit("balloon_value", &balloon_value, Bounds::Closed(0.05, 1.0));
    a->Visit("sun_elevation_deg", &sun_elevation_deg, Bounds::Closed(-90.0, 90.0));
    a->Visit("ambient", &ambient, Bounds::Closed(0.0, 1.0));
    a->Visit("sky_jitter", &sky_jitter, Bounds::Closed(0.0, 0.5));
    a->Visit("noise", &noise);
    a->Visit("exposure_gain", &exposure_gain, Bounds::Closed(0.05, 10.0));
    a->Visit("read_noise_e", &read_noise_e, Bounds::Closed(0.0, 1000.0));
    a->Visit("min_visible_fraction", &min_visible_fraction, Bounds::Closed(0.0, 1.0));
    a->Visit("contact_sheet_frames", &contact_sheet_frames, Bounds::Closed(0, 400));
    a->Visit("box_fraction", &box_fraction, Bounds::Closed(0.0, 1.0));
    a->Visit("outdoor_fraction", &outdoor_fraction, Bounds::Closed(0.0, 1.0));
    a->Visit("turbidity", &turbidity, Bounds::Closed(1.7, 10.0));
    a->Visit("cloud_cover", &cloud_cover, Bounds::Closed(0.0, 1.0));
    a->Visit("haze_per_m", &haze_per_m, Bounds::Closed(0.0, 1.0));
    a->Visit("msaa_samples", &msaa_samples, Bounds::Closed(1, 8));
    a->Visit("shadow_fraction", &shadow_fraction, Bounds::Closed(0.0, 1.0));
    a->Visit("wire_fraction", &wire_fraction, Bounds::Closed(0.0, 1.0));
    a->Visit("tether_fraction", &tether_fraction, Bounds::Closed(0.0, 1.0));
    a->Visit("birds", &birds, Bounds::Closed(0, 200));
  }
};

// The checks across fields: every range has two values, lo <= hi. Throws FieldError keyed
// "dataset.<field>".
void ValidateDatasetConfig(const DatasetConfig& d);

}  // namespace isim::scenarios
