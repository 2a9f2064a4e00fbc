// Policy-file parsing (isim_nn: Eigen + nlohmann_json only).
#include <fstream>
#include <sstream>

#include "isim/policy/method/policy_file.hpp"
#include "isim/base/errors.hpp"

namespace isim::policy::method {

const MlpSpec& PolicyFile::Network(const std::string& name) const {
  auto it = networks.find(name);
  if (it == networks.end())
    throw InputError(source + ": policy file has no network '" + name + "'");
  return it->second;
}

PolicyFile ParsePolicyFile(const nlohmann::json& doc, const std::string& source) {
  if (!doc.is_object()) throw InputError(source + ": policy file must be a JSON object");
  if (doc.value("format", std::string()) != kPolicyFileFormat)
    throw InputError(source + ": not an InterceptSim policy file (format must be '" +
                     std::string(kPolicyFileFormat) + "')");
  if (!doc.contains("version") || !doc["version"].is_number_integer() ||
      doc["version"].get<int>() != kPolicyFileVersion)
    throw InputError(source + ": unsupported policy file version (expected " +
                     std::to_string(kPolicyFileVersion) + ")");
  PolicyFile f;
  f.source = source;
  f.problem = doc.value("problem", nlohmann::json::object());
  f.config = doc.value("config", nlohmann::json::object());
  f.training = doc.value("training", nlohmann::json::object());
  if (!doc.contains("networks") || !doc["networks"].is_object() || doc["networks"].empty())
    throw InputError(source + ": policy file has no 'networks' object");
  for (auto it = doc["networks"].begin(); it != doc["networks"].end(); ++it) {
    MlpSpec s = MlpSpecFromJson(it.value(), source);
    if (s.name != it.key())
      throw InputError(source + ": network '" + it.key() + "' names itself '" + s.name + "'");
    f.networks.emplace(it.key(), std::move(s));
  }
  return f;
}

PolicyFile LoadPolicyFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open policy file");
  std::stringstream ss;
  ss << in.rdbuf();
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(ss.str());
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(path + ": malformed JSON: " + e.what());
  }
  return ParsePolicyFile(doc, path);
}

nlohmann::json PolicyFileToJson(const PolicyFile& f) {
  nlohmann::json doc;
  doc["format"] = kPolicyFileFormat;
  doc["version"] = kPolicyFileVersion;
  doc["problem"] = f.problem;
  doc["config"] = f.config;
  nlohmann::json nets = nlohmann::json::object();
  for (const auto& [name, spec] : f.networks) nets[name] = MlpSpecToJson(spec);
  doc["networks"] = nets;
  doc["training"] = f.training;
  return doc;
}

std::string DumpPolicyJson(const nlohmann::json& doc) { return doc.dump(1) + "\n"; }

IbvsNetworkPolicy::IbvsNetworkPolicy(const PolicyFile& file)
    : x_(file.Network("x")), y_(file.Network("y")) {
  const std::vector<std::string> want_x = {"pbar_x", "v_z_mps", "c_z_m"};
  const std::vector<std::string> want_y = {"pbar_y", "v_z_mps", "c_z_m"};
  if (x_.spec().input_names != want_x || x_.spec().output_dim() != 1)
    throw InputError(file.source + ": network 'x' must map (pbar_x, v_z_mps, c_z_m) -> v_x");
  if (y_.spec().input_names != want_y || y_.spec().output_dim() != 1)
    throw InputError(file.source + ": network 'y' must map (pbar_y, v_z_mps, c_z_m) -> v_y");
}

Eigen::Vector2d IbvsNetworkPolicy::Command(double pbar_x, double pbar_y, double v_z_mps,
                                           double c_z_m) {
  in_ << pbar_x, v_z_mps, c_z_m;
  const double vx = x_.Eval(in_)(0);
  in_(0) = pbar_y;
  const double vy = y_.Eval(in_)(0);
  return {vx, vy};
}

}  // namespace isim::policy::method
