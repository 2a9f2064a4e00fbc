// The interceptsim CLI end to end: exit codes, messages, nothing written on bad input,
// bit-identical outputs on repeated runs.
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "../support/cli_runner.hpp"

namespace {

namespace fs = std::filesystem;
const std::string kCli = ISIM_CLI;
const std::string kData = ISIM_TEST_DATA;
const std::string kShipped = std::string(ISIM_SOURCE_DIR) + "/scenarios/";

using Outcome = isim::testing::CliOutcome;
using isim::testing::Slurp;

Outcome RunCli(const std::string& args) { return isim::testing::RunCommand(kCli, args); }

std::string FreshDir(const std::string& name) { return isim::testing::FreshPath("isim_cli_", name); }

TEST(Cli, BadScenariosExitTwoAndWriteNothing) {
  const std::pair<const char*, const char*> cases[] = {
      {"bad_syntax.yaml", "YAML syntax error"},
      {"unknown_key.yaml", "'initial.velocty_ned_mps': unknown key"},
      {"wrong_type.yaml", "'duration_s': expected a number"},
      {"negative_mass.yaml", "'vehicle.mass_kg': value -1.1 is out of range"},
      {"missing_vehicle.yaml", "key 'vehicle': vehicle file 'vehicles/no_such_quad.yaml' not found (looked for"},
      {"does_not_exist.yaml", "does_not_exist.yaml: file not found"},
  };
  for (const auto& [file, message] : cases) {
    const std::string out = FreshDir(std::string("bad_") + file);
    const Outcome r = RunCli("fly " + kData + "/" + file + " --out " + out);
    EXPECT_EQ(r.code, 2) << file << ": " << r.output;
    EXPECT_NE(r.output.find(message), std::string::npos) << file << ": " << r.output;
    EXPECT_FALSE(fs::exists(out)) << file << ": output written despite bad input";
  }
}

// A scenario file is valid or not whichever command reads it: each hostile file stops fly and
// batch before the first run, exit 2, naming file:line:col and the key as the user wrote it.
TEST(Cli, HostileScenariosStopEveryCommandNamingFileLineAndKey) {
  const std::pair<const char*, const char*> cases[] = {
      {"camera_rate_inf.yaml", ":5:19: key 'camera.rate_hz': must be finite, got .inf"},
      {"camera_latency_inf.yaml", ":7:14: key 'camera.latency_s': must be finite, got .inf"},
      {"vary_nan_bound.yaml", ":9:46: key 'campaign.vary.target.position_ned_m[1]': values must be finite"},
      {"camera_rate_fraction.yaml", ":5:19: key 'camera.rate_hz': must be a whole number of hertz in [1, 10000], got 12.5"},
      {"missing_policy_file.yaml", ":7:25: key 'policy.params.policy_file': file not found: 'no_such_network.json'"},
      {"rates_lcm.yaml", ":4:8: key 'rates': the least common multiple of the loop rates and camera.rate_hz exceeds 1 MHz"},
  };
  for (const auto& [file, message] : cases) {
    for (const char* command : {"fly", "batch"}) {
      const std::string out = FreshDir(std::string("hostile_") + command + file);
      const Outcome r = RunCli(std::string(command) + " " + kData + "/" + file + " --out " + out);
      EXPECT_EQ(r.code, 2) << command << " " << file << ": " << r.output;
      EXPECT_NE(r.output.find(std::string(file) + message), std::string::npos) << command << " " << file << ": " << r.output;
      EXPECT_FALSE(fs::exists(out)) << command << " " << file << ": output written despite bad input";
    }
  }
}

// Each outdoor scene key (docs/rendering.md) out of range, misspelt or inconsistent stops fly
// before anything is written: exit 2, file:line:col and the key.
TEST(Cli, BadOutdoorSceneKeysExitTwoNamingFileLineAndKey) {
  const std::pair<const char*, const char*> cases[] = {
      {"msaa_samples: 16", ":5:17: key 'scene.msaa_samples': value 16 is out of range [1, 8]"},
      {"msaa_samples: 3", ":5:17: key 'scene.msaa_samples': expected 1, 2, 4 or 8, got 3"},
      {"ground: {pattern: hills}", ":5:21: key 'scene.ground.pattern': 'hills' is not one of: field, plain, terrain"},
      {"ground: {terrain: {seed: -1}}", ":5:28: key 'scene.ground.terrain.seed'"},
      {"ground: {terrain: {bump: 2}}", ":5:28: key 'scene.ground.terrain.bump': value 2 is out of range [0, 1]"},
      {"ground: {terrain: {path_width_m: .nan}}", ":5:36: key 'scene.ground.terrain.path_width_m'"},
      {"ground: {terrain: {soil_rgb: [0, 2, 0]}}", ":5:36: key 'scene.ground.terrain.soil_rgb[1]': value 2 is out of range [0, 1]"},
      {"ground: {terrain: {seedd: 2}}", ":5:22: key 'scene.ground.terrain.seedd': unknown key (did you mean 'seed'?"},
      {"sky: {model: preetham}", ":5:16: key 'scene.sky.model': 'preetham' is not one of: gradient, daylight"},
      {"sky: {model: daylight, turbidity: 20}", ":5:37: key 'scene.sky.turbidity': value 20 is out of range [1.7, 10]"},
      {"sky: {model: daylight, cloud_cover: 1.5}", ":5:39: key 'scene.sky.cloud_cover': value 1.5 is out of range [0, 1]"},
      {"sky: {cloud_cover: 0.5}", ":5:22: key 'scene.sky.cloud_cover': clouds need sky.model daylight"},
      {"sky: {haze_per_m: -1}", ":5:21: key 'scene.sky.haze_per_m': value -1 is out of range [0, 1]"},
      {"distractors: [{kind: box, size_m: [1, 0, 1]}]", ":5:41: key 'scene.distractors[0].size_m[1]': value 0 is out of range (0, 100]"},
      {"distractors: [{kind: box, size_m: [1, 1, 3], height_m: 2}]", ":5:58: key 'scene.distractors[0].height_m': a box needs height_m >= size_m[2]"},
      {"shadows: {map_px: 100}", ":5:21: key 'scene.shadows.map_px': value 100 is out of range [256, 8192]"},
      {"shadows: {extent_m: 5}", ":5:23: key 'scene.shadows.extent_m': value 5 is out of range [10, 2000]"},
      {"shadows: {enable: true}", ":5:13: key 'scene.shadows.enable': unknown key (did you mean 'enabled'?"},
      {"distractors: [{kind: wire, end_W_m: [0, 0, 0]}]", ":5:39: key 'scene.distractors[0].end_W_m': a wire needs its ends at least 0.1 m apart"},
      {"distractors: [{kind: wire, end_W_m: [0, 9, 0], sag_m: 7}]", ":5:57: key 'scene.distractors[0].sag_m': a wire needs sag_m < height_m"},
      {"distractors: [{kind: wire, end_W_m: [0, 9, 0], sag_m: -1}]", ":5:57: key 'scene.distractors[0].sag_m': value -1 is out of range [0, 1000]"},
      {"distractors: [{kind: wire, endW_m: [0, 9, 0]}]", ":5:30: key 'scene.distractors[0].endW_m': unknown key (did you mean 'end_W_m'?"},
      {"balloon: {tether: {radius_m: 0}}", ":5:32: key 'scene.balloon.tether.radius_m': value 0 is out of range [0.0005, 0.1]"},
      {"balloon: {tether: {enable: true}}", ":5:22: key 'scene.balloon.tether.enable': unknown key (did you mean 'enabled'?"},
      {"birds: {north_m: [5]}", ":5:20: key 'scene.birds.north_m': expected [lo, hi], got 1 values"},
      {"birds: {count: -1}", ":5:18: key 'scene.birds.count': value -1 is out of range [0, 1000]"},
      {"birds: {span_m: 9}", ":5:19: key 'scene.birds.span_m': value 9 is out of range [0.1, 5]"},
      {"birds: {height_m: [30, 10]}", ":5:21: key 'scene.birds.height_m': lo must not exceed hi"},
      {"birds: {cout: 3}", ":5:11: key 'scene.birds.cout': unknown key (did you mean 'count'?"},
      {"quality: ultra", ":5:12: key 'scene.quality': 'ultra' is not one of: high, medium, low"},
      {"qualty: low", ":5:3: key 'scene.qualty': unknown key (did you mean 'quality'?"},
      {"distractors: [{kind: boxx}]", ":5:24: key 'scene.distractors[0].kind': 'boxx' is not one of: pole, tree, sphere, box, wire"},
      {"distractors: [{kind: box, sizem: [1, 1, 1]}]", ":5:29: key 'scene.distractors[0].sizem': unknown key (did you mean 'size_m'?"},
  };
  const std::string dir = FreshDir("bad_outdoor_scene");
  fs::create_directories(dir);
  int i = 0;
  for (const auto& [line, message] : cases) {
    const std::string path = dir + "/scene" + std::to_string(i++) + ".yaml";
    std::ofstream(path) << "name: t\nvehicle: vehicles/paper_quad.yaml\nduration_s: 0.1\nscene:\n  "
                        << line << "\n";
    const std::string out = dir + "/out";
    const Outcome r = RunCli("fly " + path + " --out " + out);
    EXPECT_EQ(r.code, 2) << line << ": " << r.output;
    EXPECT_NE(r.output.find(path + message), std::string::npos) << line << ": " << r.output;
    EXPECT_FALSE(fs::exists(out)) << line << ": output written despite bad input";
  }
}

// An ONNX detector scenario in its own folder: `model` as written, the other keys as given.
std::string OnnxScenario(const std::string& dir, const std::string& model, const std::string& size,
                         const std::string& layout, double duration_s = 0.5) {
  fs::create_directories(dir);
  const std::string path = dir + "/scenario.yaml";
  std::ofstream(path) << "name: onnx_detector\n"
                      << "vehicle: vehicles/paper_quad.yaml\n"
                      << "duration_s: " << duration_s << "\n"
                      << "initial: {position_ned_m: [0, 0, -10]}\n"
                      << "target: {present: true, position_ned_m: [45, 2, -11], radius_m: 0.3}\n"
                      << "camera: {rate_hz: 10}\n"
                      << "sensor:\n"
                      << "  source: render\n"
                      << "  detector: {type: onnx, model: " << model << ", input_size: " << size
                      << ", layout: " << layout << "}\n"
                      << "commands:\n"
                      << "  - {t_s: 0, velocity_ned_mps: [8, 0, 0]}\n";
  return path;
}

// Bad detector models stop fly and batch before the first run: exit 2, the scenario's
// file:line:col, the key and the model file named, nothing written.
TEST(Cli, BadOnnxModelsStopFlyAndBatchNamingFileAndKey) {
  const std::string tiny = std::string(ISIM_SOURCE_DIR) + "/tests/render/data/";
  const std::string dir = FreshDir("onnx_models");
  fs::create_directories(dir);
  std::ofstream(dir + "/garbage.onnx", std::ios::binary) << std::string(2000, '\x7f');
  std::ofstream(dir + "/truncated.onnx", std::ios::binary)
      << Slurp(tiny + "tiny_yolov5.onnx").substr(0, 400);
  struct Case {
    const char* name;
    std::string model, size, layout, message;
  };
  const Case cases[] = {
      {"missing", "no_such_model.onnx", "[320, 192]", "yolov5", "file not found: 'no_such_model.onnx'"},
      {"garbage", "../isim_cli_onnx_models/garbage.onnx", "[320, 192]", "yolov5",
       "garbage.onnx: cv::dnn cannot read it as an ONNX model"},
      {"truncated", "../isim_cli_onnx_models/truncated.onnx", "[320, 192]", "yolov5",
       "truncated.onnx: cv::dnn cannot read it as an ONNX model"},
      {"bad_size", tiny + "tiny_yolov5.onnx", "[330, 192]", "yolov5",
       "tiny_yolov5.onnx: the network rejects input size 330x192"},
      {"layout", tiny + "tiny_yolov8.onnx", "[256, 256]", "yolov5",
       "tiny_yolov8.onnx: output tensor [1 x 5 x 3] does not fit layout 'yolov5'"},
  };
  for (const Case& c : cases) {
    const std::string scenario = OnnxScenario(FreshDir(std::string("onnx_") + c.name), c.model, c.size, c.layout);
    for (const char* command : {"fly", "batch"}) {
      const std::string out = FreshDir(std::string("onnx_out_") + command + c.name);
      const Outcome r = RunCli(std::string(command) + " " + scenario + " --out " + out);
      EXPECT_EQ(r.code, 2) << command << " " << c.name << ": " << r.output;
      EXPECT_NE(r.output.find(scenario + ":9:"), std::string::npos) << command << " " << c.name << ": " << r.output;
      EXPECT_NE(r.output.find("key 'sensor.detector.model': "), std::string::npos) << r.output;
      EXPECT_NE(r.output.find(c.message), std::string::npos) << command << " " << c.name << ": " << r.output;
      EXPECT_FALSE(fs::exists(out)) << command << " " << c.name << ": output written despite bad input";
    }
  }
}

// The learned detector in the loop: a model resolved beside the scenario flies.
TEST(Cli, OnnxDetectorFliesInTheLoop) {
  const std::string dir = FreshDir("onnx_fly");
  fs::create_directories(dir);
  fs::copy_file(std::string(ISIM_SOURCE_DIR) + "/tests/render/data/tiny_boxes.onnx", dir + "/tiny_boxes.onnx");
  const std::string scenario = OnnxScenario(dir, "tiny_boxes.onnx", "[320, 192]", "boxes");
  const std::string out = FreshDir("onnx_fly_out");
  const Outcome r = RunCli("fly " + scenario + " --out " + out);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(fs::exists(out + "/trajectory.csv"));
  EXPECT_NE(Slurp(out + "/scenario.resolved.yaml").find("type: onnx"), std::string::npos);
}

// The progress line names what it counts: "batch: N/M runs, R runs/s, ETA E s" for a batch,
// "dataset: N/M frames, R frames/s, ETA E s" for a dataset (plain lines when stderr is not a
// terminal, ending with the last item).
TEST(Cli, ProgressLinesNameWhatTheyCount) {
  const struct {
    std::string args, line, last;
  } cases[] = {
      {"batch " + kShipped + "paper_balloon_15ms.yaml --runs 3 --jobs 1 --no-traces --out " +
           FreshDir("progress_batch"),
       R"(batch: [1-3]/3 runs, [0-9.]+ runs/s, ETA [0-9]+ s)", "batch: 3/3 runs, "},
      {"dataset " + kShipped + "detector_dataset.yaml --frames 4 --backend null --out " + FreshDir("progress_dataset"),
       R"(dataset: [1-4]/4 frames, [0-9.]+ frames/s, ETA [0-9]+ s)", "dataset: 4/4 frames, "},
  };
  for (const auto& c : cases) {
    const Outcome r = RunCli(c.args);
    ASSERT_EQ(r.code, 0) << c.args << ": " << r.output;
    std::istringstream in(r.output);
    int progress = 0;
    for (std::string line; std::getline(in, line);)
      if (std::regex_search(line, std::regex("^[a-z]+: [0-9]+/"))) {  // a progress line, not the summary
        EXPECT_TRUE(std::regex_match(line, std::regex(c.line))) << line;
        ++progress;
      }
    EXPECT_GE(progress, 1) << r.output;
    EXPECT_NE(r.output.find(c.last), std::string::npos) << r.output;
  }
}

TEST(Cli, UsageErrorsExitTwo) {
  EXPECT_EQ(RunCli("fly").code, 2);
  EXPECT_EQ(RunCli("no-such-command").code, 2);
  EXPECT_EQ(RunCli("--help").code, 0);
}

TEST(Cli, FlyWritesTrajectoryAndResolvedScenario) {
  const std::string out = FreshDir("fly");
  const Outcome r = RunCli("fly " + kShipped + "velocity_step.yaml --out " + out);
  ASSERT_EQ(r.code, 0) << r.output;
  const std::string csv = Slurp(out + "/trajectory.csv");
  const std::string header = csv.substr(0, csv.find('\n'));
  for (const char* col : {"t_s", "p_n_m", "p_e_m", "p_d_m", "v_n_mps", "v_e_mps", "v_d_mps",
                          "roll_rad", "pitch_rad", "yaw_rad", "vsp_n_mps", "vsp_e_mps",
                          "vsp_d_mps", "u0", "u1", "u2", "u3"})
    EXPECT_NE(header.find(col), std::string::npos) << col;
  // 24 s at 100 Hz, both ends included, plus the header.
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 2402);
  const std::string resolved = Slurp(out + "/scenario.resolved.yaml");
  EXPECT_NE(resolved.find("MPC_TILTMAX_AIR"), std::string::npos);
  EXPECT_NE(resolved.find("mass_kg: 1.1"), std::string::npos);
  // The resolved scenario flies again to the same trajectory.
  const std::string out2 = FreshDir("fly_resolved");
  ASSERT_EQ(RunCli("fly " + out + "/scenario.resolved.yaml --out " + out2).code, 0);
  EXPECT_EQ(Slurp(out2 + "/trajectory.csv"), csv);
}

TEST(Cli, SameScenarioGivesBitIdenticalTrajectory) {
  const std::string a = FreshDir("det_a"), b = FreshDir("det_b");
  ASSERT_EQ(RunCli("fly " + kShipped + "velocity_step.yaml --out " + a).code, 0);
  ASSERT_EQ(RunCli("fly " + kShipped + "velocity_step.yaml --out " + b).code, 0);
  const std::string ca = Slurp(a + "/trajectory.csv");
  EXPECT_GT(ca.size(), 10000u);
  EXPECT_EQ(ca, Slurp(b + "/trajectory.csv"));
}

// Recording a video (the camera track kept, the run re-rendered afterwards) changes nothing
// that was simulated: the same result.json, trajectory.csv and trace.csv as without it.
TEST(Cli, VideoRecordingDoesNotChangeTheRun) {
  const std::string plain = FreshDir("novideo"), video = FreshDir("video");
  ASSERT_EQ(RunCli("fly " + kShipped + "paper_balloon_15ms.yaml --out " + plain).code, 0);
  const Outcome r = RunCli("fly " + kShipped + "paper_balloon_15ms.yaml --out " + video + " --video " + video + "/run.mp4");
  ASSERT_EQ(r.code, 0) << r.output;
  ASSERT_TRUE(fs::exists(video + "/run.mp4"));
  for (const char* f : {"/result.json", "/trajectory.csv", "/trace.csv"}) EXPECT_EQ(Slurp(video + f), Slurp(plain + f)) << f;
}

}  // namespace

namespace {

// A scenario file of one line changed from the paper's: the vehicle by absolute path, `key: old`
// replaced by `key: new`.
std::string PaperWith(const std::string& dir, const std::string& old_text, const std::string& new_text) {
  fs::create_directories(dir);
  std::string text = Slurp(kShipped + "paper_balloon_15ms.yaml");
  const auto replace = [&](const std::string& a, const std::string& b) {
    const std::size_t at = text.find(a);
    EXPECT_NE(at, std::string::npos) << a;
    if (at != std::string::npos) text.replace(at, a.size(), b);
  };
  replace("vehicle: vehicles/paper_quad.yaml", "vehicle: " + kShipped + "vehicles/paper_quad.yaml");
  replace("policy_file: policy/networks/paper_ibvs.json",
          "policy_file: " + std::string(ISIM_SOURCE_DIR) + "/policy/networks/paper_ibvs.json");
  if (!old_text.empty()) replace(old_text, new_text);
  std::ofstream(dir + "/scenario.yaml") << text;
  return dir + "/scenario.yaml";
}

// Lengths, positions and radii have physical bounds: a balloon of radius 1e308 m or a start
// 1e308 m away is bad input (exit 2, file:line:key), not a "hit" or a flight.
TEST(Cli, LengthsPositionsAndRadiiHavePhysicalBounds) {
  const std::pair<const char*, const char*> cases[] = {
      {"radius_m: 0.15", "radius_m: 1.0e308"},
      {"position_ned_m: [0, 0, -10]", "position_ned_m: [1.0e308, 0, -10]"},
  };
  for (const auto& [old_text, new_text] : cases) {
    const std::string dir = FreshDir("bounds");
    const std::string scn = PaperWith(dir, old_text, new_text);
    const Outcome r = RunCli("fly " + scn + " --out " + dir + "/out");
    EXPECT_EQ(r.code, 2) << new_text << ": " << r.output;
    EXPECT_NE(r.output.find("is out of range"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(dir + "/out")) << new_text;
  }
}

// The wrong kind of file is named as such, with what takes it.
TEST(Cli, TheWrongKindOfFileIsNamedAsSuch) {
  const std::string policy = std::string(ISIM_SOURCE_DIR) + "/policy/networks/paper_ibvs.json";
  const std::string config = std::string(ISIM_SOURCE_DIR) + "/policy/configs/paper_ibvs_train.yaml";
  const std::string scenario = kShipped + "paper_balloon_15ms.yaml";
  const std::string dir = FreshDir("kinds");
  const std::pair<std::string, std::string> cases[] = {
      {"fly " + policy + " --out " + dir + "/a", "this is a policy file (JSON), not a scenario file (YAML); to fly this policy"},
      {"batch " + config + " --out " + dir + "/b", "this is a training config (YAML) for `interceptsim train`"},
      {"verify " + scenario + " --out " + dir + "/c", "this is a scenario file (YAML), not a policy file (JSON"},
      {"train " + scenario + " --out " + dir + "/d.json", "this is a scenario file (YAML), not a training config"},
      {"fly " + kShipped + " --out " + dir + "/e", "is a folder, not a file"},
  };
  for (const auto& [args, message] : cases) {
    const Outcome r = RunCli(args);
    EXPECT_EQ(r.code, 2) << args << ": " << r.output;
    EXPECT_NE(r.output.find(message), std::string::npos) << args << ": " << r.output;
  }
  EXPECT_FALSE(fs::exists(dir)) << "output written despite bad input";
}

// fly and batch --policy FILE fly that policy: the resolved scenario names it (absolute), and
// flying the shipped network through --policy gives the shipped scenario's own results; bad
// uses exit 2 naming the option.
TEST(Cli, PolicyOptionFliesTheGivenPolicyFile) {
  const std::string network = std::string(ISIM_SOURCE_DIR) + "/policy/networks/paper_ibvs.json";
  const std::string dir = FreshDir("policy_option");
  // A copy of the network elsewhere, so the override is visible in the resolved scenario.
  fs::create_directories(dir);
  fs::copy_file(network, dir + "/copy.json");
  const Outcome own = RunCli("fly " + kShipped + "paper_balloon_15ms.yaml --out " + dir + "/own");
  const Outcome over = RunCli("fly " + kShipped + "paper_balloon_15ms.yaml --policy " + dir + "/copy.json --out " + dir + "/over");
  ASSERT_EQ(own.code, 0) << own.output;
  ASSERT_EQ(over.code, 0) << over.output;
  EXPECT_EQ(Slurp(dir + "/own/trajectory.csv"), Slurp(dir + "/over/trajectory.csv"));
  EXPECT_NE(Slurp(dir + "/over/scenario.resolved.yaml").find("policy_file: " + fs::canonical(dir).string() + "/copy.json"),
            std::string::npos);
  const Outcome batch = RunCli("batch " + kShipped + "paper_balloon_15ms.yaml --runs 2 --no-progress --policy " + dir +
                               "/copy.json --out " + dir + "/batch");
  ASSERT_EQ(batch.code, 0) << batch.output;
  EXPECT_NE(Slurp(dir + "/batch/scenario.resolved.yaml").find("/copy.json"), std::string::npos);
  const std::pair<std::string, std::string> bad[] = {
      {"fly " + kShipped + "velocity_step.yaml --policy " + network, "has no policy to replace"},
      {"fly " + kShipped + "paper_balloon_15ms.yaml --policy " + dir + "/nope.json", "--policy " + dir + "/nope.json: key 'policy.params.policy_file': file not found"},
      {"batch " + kShipped + "paper_balloon_15ms.yaml --policy " + kShipped + "velocity_step.yaml", "expected a policy file (.json)"},
      {"fly " + kShipped + "paper_balloon_15ms.yaml --policy " + kShipped + "x.json", "file not found"},
  };
  for (const auto& [args, message] : bad) {
    const Outcome r = RunCli(args + " --out " + dir + "/bad");
    EXPECT_EQ(r.code, 2) << args << ": " << r.output;
    EXPECT_NE(r.output.find(message), std::string::npos) << args << ": " << r.output;
    EXPECT_FALSE(fs::exists(dir + "/bad")) << args;
  }
}

}  // namespace

namespace {

// Each bad `line` under sensor.<section> stops fly before the first run: exit 2, the scenario's
// file:line (the key's line) and sensor.<section>.<key> named, nothing written.
void ExpectBadSensorKeys(const std::string& section,
                         const std::vector<std::pair<const char*, const char*>>& cases) {
  const std::string dir = FreshDir(section + "_keys");
  fs::create_directories(dir);
  const std::string scenario = dir + "/scenario.yaml";
  for (const auto& [line, key] : cases) {
    std::ofstream(scenario) << "name: " << section << "_keys\n"
                            << "vehicle: vehicles/paper_quad.yaml\n"
                            << "duration_s: 0.3\n"
                            << "initial: {position_ned_m: [0, 0, -10]}\n"
                            << "target: {present: true, position_ned_m: [30, 0, -10], radius_m: 0.3}\n"
                            << "sensor:\n"
                            << "  " << section << ":\n"
                            << "    " << line << "\n"
                            << "commands:\n"
                            << "  - {t_s: 0, velocity_ned_mps: [1, 0, 0]}\n";
    const std::string out = FreshDir(section + "_out_" + key);
    const Outcome r = RunCli("fly " + scenario + " --out " + out);
    EXPECT_EQ(r.code, 2) << line << ": " << r.output;
    EXPECT_NE(r.output.find(scenario + ":8:"), std::string::npos) << line << ": " << r.output;
    EXPECT_NE(r.output.find("key 'sensor." + section + "." + key + "'"), std::string::npos)
        << line << ": " << r.output;
    EXPECT_FALSE(fs::exists(out)) << line << ": output written despite bad input";
  }
}

// The tracker's keys (whether the tracker is enabled or not).
TEST(Cli, BadTrackerKeysExitTwoNamingFileLineAndKey) {
  ExpectBadSensorKeys("tracker", {
      {"enabled: maybe", "enabled"},
      {"gate_chi2: -1", "gate_chi2"},
      {"process_noise_px_s2: -5", "process_noise_px_s2"},
      {"measurement_noise_px: 0", "measurement_noise_px"},
      {"initial_speed_px_s: -1", "initial_speed_px_s"},
      {"confirm_hits: 0", "confirm_hits"},
      {"confirm_hits: 1.5", "confirm_hits"},
      {"confirm_window: 1", "confirm_window"},  // below confirm_hits (2)
      {"max_coast_frames: -1", "max_coast_frames"},
      {"max_coast: 3", "max_coast"},            // unknown key
      {"search: {crop: sometimes}", "search.crop"},
      {"search: {crop_scale: 0}", "search.crop_scale"},
      {"search: {acquire: everywhere}", "search.acquire"},
      {"search: {tile_overlap: 0.95}", "search.tile_overlap"},
      {"stabilise: maybe", "stabilise"},
  });
}

// The detector's colour check (the HSV detector's section: no model needed).
TEST(Cli, BadColourCheckKeysExitTwoNamingFileLineAndKey) {
  ExpectBadSensorKeys("detector", {
      {"colour_check: {enabled: perhaps}", "colour_check.enabled"},
      {"colour_check: {max_hue_deg: 200}", "colour_check.max_hue_deg"},
      {"colour_check: {max_hue_deg: .nan}", "colour_check.max_hue_deg"},
      {"colour_check: {ring_px: 0}", "colour_check.ring_px"},
      {"colour_check: {ring: 3}", "colour_check.ring"},
      {"color_check: {enabled: true}", "color_check"},
  });
}

}  // namespace
