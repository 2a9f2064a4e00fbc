// interceptsim dataset: render the frames of dataset.hpp on J threads, label them, write the
// folder whole (DIR.partial-PID renamed to DIR).
#include "isim/perception/dataset.hpp"

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>
#include "isim/render/image_files.hpp"
#include <opencv2/imgproc.hpp>

#include "isim/base/atomic_file.hpp"
#include "isim/base/errors.hpp"
#include "isim/scenarios/scenario_file.hpp"
#include "isim/base/progress_line.hpp"
#include "isim/perception/contact_sheet.hpp"

namespace isim::perception {

namespace fs = std::filesystem;

namespace {

struct FrameResult {
  DatasetFrameSpec spec;
  render::TargetLabel label;
  std::string file;  // images/<split>/NNNNNN.png, relative to DIR
  cv::Mat thumb;     // for the contact sheet (first frames only)
};

std::string FrameName(int index) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "%06d", index);
  return buf;
}

// The frame as the camera sees it: the renderer's view through the camera effects.
cv::Mat RenderFrame(render::Renderer* renderer, const render::CameraConfig& camera,
                    const DatasetFrameSpec& f) {
  render::EffectsCamera effects(camera, f.effects);
  std::mt19937_64 rng(f.noise_seed);
  cv::Mat bgra, bgr;
  effects.Render(renderer, f.world, &rng, &bgra);
  cv::cvtColor(bgra, bgr, cv::COLOR_BGRA2BGR);
  return bgr;
}

render::PixelMapping MappingOf(const render::CameraConfig& camera, const render::CameraEffectsConfig& e) {
  render::PixelMapping m;
  if (!e.distortion.enabled()) return m;
  const render::Intrinsics K = render::IntrinsicsOf(camera);
  m.ideal_to_output = [K, d = e.distortion](const Eigen::Vector2d& p) { return render::DistortPixel(K, d, p); };
  m.output_to_ideal = [K, d = e.distortion](const Eigen::Vector2d& p) { return render::UndistortPixel(K, d, p); };
  return m;
}

FrameResult MakeFrame(const scenarios::ScenarioFile& file, const render::RenderConfig& render_config,
                      std::uint64_t seed, int index, int frames, const fs::path& tmp, int thumbs) {
  const scenarios::Scenario& s = file.scenario;
  FrameResult r;
  r.spec = SampleDatasetFrame(s, file.campaign, seed, index, frames);
  const DatasetFrameSpec& f = r.spec;
  std::unique_ptr<render::Renderer> renderer = render::CreateRenderer(render_config, s.camera, f.scene);
  const cv::Mat image = RenderFrame(renderer.get(), s.camera, f);
  const render::SceneState state = render::SceneStateOf(f.world);
  const render::CameraPose pose = render::StrapdownPose(s.camera, f.world.q_WB, f.world.p_WB_W);
  render::TargetLabelConfig lc;
  lc.min_visible_fraction = s.dataset.min_visible_fraction;
  // The null back-end draws no distractors: nothing of them may hide the balloon.
  render::SceneConfig drawn = f.scene;
  if (renderer->backend() == "null") drawn.distractors.clear();
  r.label = render::LabelTarget(render::IntrinsicsOf(s.camera), pose, state, drawn, lc, MappingOf(s.camera, f.effects));
  r.file = std::string("images/") + (f.val ? "val/" : "train/") + FrameName(index) + ".png";
  if (!isim::render::WriteImageFile((tmp / r.file).string(), image))
    throw std::runtime_error((tmp / r.file).string() + ": cannot write PNG");
  if (index < thumbs) r.thumb = Thumbnail(image, r.label, index);
  return r;
}

// YOLO line "0 cx cy w h", normalised; the box's pixel-edge coordinates in [0, W] x [0, H].
std::string YoloLine(const render::TargetLabel& l, int W, int H) {
  const double x0 = l.bbox_px(0) + 0.5, y0 = l.bbox_px(1) + 0.5, x1 = l.bbox_px(2) + 0.5, y1 = l.bbox_px(3) + 0.5;
  char buf[128];
  std::snprintf(buf, sizeof buf, "0 %.6f %.6f %.6f %.6f\n", 0.5 * (x0 + x1) / W, 0.5 * (y0 + y1) / H, (x1 - x0) / W,
                (y1 - y0) / H);
  return buf;
}

nlohmann::json Coco(const std::vector<FrameResult>& results, bool val, int W, int H) {
  nlohmann::json images = nlohmann::json::array(), annotations = nlohmann::json::array();
  int ann = 0;
  for (const FrameResult& r : results) {
    if (r.spec.val != val) continue;
    images.push_back({{"id", r.spec.index}, {"file_name", r.file}, {"width", W}, {"height", H}});
    if (!r.label.labelled) continue;
    const Eigen::Vector4d& b = r.label.bbox_px;
    const double w = b(2) - b(0), h = b(3) - b(1);
    annotations.push_back({{"id", ++ann}, {"image_id", r.spec.index}, {"category_id", 1},
                           {"bbox", {b(0) + 0.5, b(1) + 0.5, w, h}}, {"area", w * h}, {"iscrowd", 0},
                           {"distance_m", r.label.distance_m}, {"visible_fraction", r.label.visible_fraction}});
  }
  return {{"info", {{"description", "InterceptSim synthetic balloon frames"}}},
          {"images", images},
          {"annotations", annotations},
          {"categories", {{{"id", 1}, {"name", "balloon"}}}}};
}

std::string FramesCsv(const std::vector<FrameResult>& results) {
  std::ostringstream o;
  o.precision(9);
  o << "index,split,file,labelled,balloon_in_view,distance_m,radius_m,in_image_fraction,unoccluded_fraction,"
       "visible_fraction,occluder,u_min_px,v_min_px,u_max_px,v_max_px,speed_mps,exposure_gain,read_noise_e,"
       "distractors,sun_elevation_deg,ambient\n";
  for (const FrameResult& r : results) {
    const DatasetFrameSpec& f = r.spec;
    const render::TargetLabel& l = r.label;
    o << f.index << ',' << (f.val ? "val" : "train") << ',' << r.file << ',' << int(l.labelled) << ','
      << int(f.balloon_in_view) << ',' << l.distance_m << ',' << f.world.target_radius_m << ','
      << l.in_image_fraction << ',' << l.unoccluded_fraction << ',' << l.visible_fraction << ',' << l.occluder;
    for (int k = 0; k < 4; ++k) o << ',' << (l.labelled ? l.bbox_px(k) : 0.0);
    o << ',' << f.world.v_WB_W.norm() << ',' << f.exposure_gain << ',' << f.read_noise_e << ','
      << f.scene.distractors.size() << ',' << f.scene.sky.sun_elevation_deg << ',' << f.scene.sky.ambient << '\n';
  }
  return o.str();
}

cv::Mat ContactSheetOf(const std::vector<FrameResult>& results, int count) {
  std::vector<cv::Mat> thumbs;
  for (const FrameResult& r : results)
    if (!r.thumb.empty() && static_cast<int>(thumbs.size()) < count) thumbs.push_back(r.thumb);
  return ContactSheet(thumbs);
}

}  // namespace

DatasetSummary WriteDataset(const DatasetOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  if (o.frames < 1) throw InputError("--frames must be at least 1");
  if (o.jobs < 1) throw InputError("--jobs must be at least 1");
  scenarios::ScenarioFile file = scenarios::LoadScenarioFile(o.scenario_path);
  if (o.clean) {
    file.scenario.sensor.effects = render::CameraEffectsConfig();
    file.scenario.dataset.noise = false;
  }
  const scenarios::Scenario& s = file.scenario;
  if (!s.target.present)
    throw InputError(o.scenario_path + ": key 'target.present': a dataset needs a target (present: true)");
  render::RenderConfig rc = s.sensor.render;
  if (!o.backend.empty()) rc.backend = o.backend;
  std::error_code ec;
  const fs::path out(o.out_dir);
  if (fs::exists(out, ec)) throw InputError(o.out_dir + ": already exists (the dataset command writes a new folder)");
  if (out.has_parent_path()) EnsureDirectory(out.parent_path().string());
  const fs::path tmp = out.string() + ".partial-" + std::to_string(::getpid());
  fs::remove_all(tmp, ec);
  for (const char* d : {"images/train", "images/val", "labels/train", "labels/val"}) fs::create_directories(tmp / d);

  DatasetSummary summary;
  try {
    // Render on J threads; each frame is independent of the others.
    std::vector<FrameResult> results(o.frames);
    std::atomic<int> next{0}, done{0};
    std::mutex failure_mutex;
    std::string failure;
    ProgressLine progress(o.progress, "dataset", "frames", o.frames, static_cast<std::size_t>(o.frames));
    std::mutex progress_mutex;
    auto work = [&]() {
      for (int i; (i = next++) < o.frames;) {
        try {
          results[i] = MakeFrame(file, rc, o.seed, i, o.frames, tmp, s.dataset.contact_sheet_frames);
        } catch (const std::exception& e) {
          std::lock_guard<std::mutex> lock(failure_mutex);
          if (failure.empty()) failure = "frame " + std::to_string(i) + ": " + e.what();
          next = o.frames;
          return;
        }
        std::lock_guard<std::mutex> lock(progress_mutex);
        progress.Done(static_cast<std::size_t>(done++));
      }
    };
    std::vector<std::thread> threads;
    for (int j = 1; j < std::min(o.jobs, o.frames); ++j) threads.emplace_back(work);
    work();
    for (auto& t : threads) t.join();
    if (!failure.empty()) throw std::runtime_error(failure);

    const int W = s.camera.width_px, H = s.camera.height_px;
    for (const FrameResult& r : results) {
      const std::string split = r.spec.val ? "val" : "train";
      WriteFileAtomic((tmp / "labels" / split / (FrameName(r.spec.index) + ".txt")).string(),
                      r.label.labelled ? YoloLine(r.label, W, H) : std::string());
      ++(r.spec.val ? summary.val : summary.train);
      summary.labelled += r.label.labelled;
      const BalloonView view = ClassifyBalloonView(r.label.labelled, r.label.visible_fraction,
                                                   r.label.in_image_fraction, r.label.unoccluded_fraction);
      summary.all.Add(view);
      (r.spec.val ? summary.val_frames : summary.train_frames).Add(view);
    }
    WriteFileAtomic((tmp / "annotations_train.json").string(), Coco(results, false, W, H).dump(1) + "\n");
    WriteFileAtomic((tmp / "annotations_val.json").string(), Coco(results, true, W, H).dump(1) + "\n");
    WriteFileAtomic((tmp / "frames.csv").string(), FramesCsv(results));
    WriteFileAtomic((tmp / "dataset.yaml").string(),
                    "# YOLO-style index of this dataset (interceptsim dataset " + o.scenario_path + " --frames " +
                        std::to_string(o.frames) + " --seed " + std::to_string(o.seed) +
                        ")\npath: .\ntrain: images/train\nval: images/val\nnc: 1\nnames: [balloon]\n");
    WriteFileAtomic((tmp / "scenario.resolved.yaml").string(), scenarios::ResolvedScenarioYaml(s));
    const cv::Mat sheet = ContactSheetOf(results, s.dataset.contact_sheet_frames);
    if (!sheet.empty() && !isim::render::WriteImageFile((tmp / "contact_sheet.png").string(), sheet))
      throw std::runtime_error((tmp / "contact_sheet.png").string() + ": cannot write PNG");
    fs::rename(tmp, out);
  } catch (...) {
    fs::remove_all(tmp, ec);
    throw;
  }
  summary.frames = o.frames;
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return summary;
}

}  // namespace isim::perception
