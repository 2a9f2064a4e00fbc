// The JSON policy file written by `interceptsim train`:
//
//   {
//     "format": "interceptsim.mlp_policy", "version": 1,
//     "problem": {...},            // what the networks were trained for (name, axes, D, RoI, eta)
//     "config": {...},             // the fully resolved training config (defaults included)
//     "networks": {"x": {...MlpSpec...}, "y": {...}},
//     "training": {"x": {"loss_curve": [...], "dataset": {...}}, ...}
//   }
//
// Loading needs only Eigen and nlohmann_json (isim_nn), never LibTorch.
#pragma once

#include <map>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "isim/policy/method/mlp.hpp"

namespace isim::policy::method {

inline constexpr const char* kPolicyFileFormat = "interceptsim.mlp_policy";
inline constexpr int kPolicyFileVersion = 1;

struct PolicyFile {
  std::string source;                     // path it was read from (for messages)
  nlohmann::json problem;                 // "problem" section
  nlohmann::json config;                  // "config" section
  nlohmann::json training;                // "training" section (curves, dataset stats)
  std::map<std::string, MlpSpec> networks;

  // The network named `name`; throws isim::InputError if the file has none.
  const MlpSpec& Network(const std::string& name) const;
};

// Parses a policy document; throws isim::InputError naming `source` on any defect.
PolicyFile ParsePolicyFile(const nlohmann::json& doc, const std::string& source);
// Parses the JSON text of a policy file; throws isim::InputError naming `source` when it is
// malformed or invalid.
PolicyFile ParsePolicyJson(const std::string& text, const std::string& source);
// Reads and parses a file; throws isim::InputError when missing, malformed or invalid.
PolicyFile LoadPolicyFile(const std::string& path);
// The same, parsed once per process for a given file (path, size and modification time): the
// runs of a campaign share it. Thread-safe.
std::shared_ptr<const PolicyFile> LoadPolicyFileShared(const std::string& path);
// The JSON document for a PolicyFile (inverse of ParsePolicyFile).
nlohmann::json PolicyFileToJson(const PolicyFile& file);
// Canonical text of a policy document: 1-space indent, newline-terminated, byte-stable.
std::string DumpPolicyJson(const nlohmann::json& doc);

// The case-study command: (pbar_x, pbar_y, v_z, c_z) -> (v_x, v_y) in the gimbal camera frame,
// from the two networks "x" (inputs pbar_x, v_z_mps, c_z_m) and "y" (pbar_y, v_z_mps, c_z_m).
// One instance per thread (holds scratch).
class IbvsNetworkPolicy {
 public:
  explicit IbvsNetworkPolicy(const PolicyFile& file);
  // pbar: normalised gimbal image coordinates (-); v_z in m/s; c_z in m. Returns m/s.
  Eigen::Vector2d Command(double pbar_x, double pbar_y, double v_z_mps, double c_z_m);

 private:
  MlpEvaluator x_, y_;
};

}  // namespace isim::policy::method
