// Policy-file parsing (isim_nn: Eigen + nlohmann_json only).
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <vector>

#include "isim/policy/method/policy_file.hpp"
#include "isim/base/errors.hpp"
#include "isim/base/yaml_archive.hpp"

namespace isim::policy::method {

const MlpSpec& PolicyFile::Network(const std::string& name) const {
  auto it = networks.find(name);
  if (it == networks.end())
    throw InputError(source + ": policy file has no network '" + name + "'");
  return it->second;
}

PolicyFile ParsePolicyFile(const nlohmann::json& doc, const std::string& source) {
  if (!doc.is_object()) throw InputError(source + ": policy file must be a JSON object");
  // No json::value() or get<int>() here: the first throws type_error for a non-string format,
  // the second wraps a version such as 4294967297 round to 1.
  const auto format = doc.find("format");
  if (format == doc.end() || !format->is_string() || format->get<std::string>() != kPolicyFileFormat)
    throw InputError(source + ": not an InterceptSim policy file (format must be '" +
                     std::string(kPolicyFileFormat) + "')");
  const auto version = doc.find("version");
  if (version == doc.end() || !version->is_number_integer() || *version != kPolicyFileVersion)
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
    MlpSpec s = MlpSpecFromJson(it.value(), source, "networks." + it.key());
    if (s.name != it.key())
      throw InputError(source + ": network '" + it.key() + "' names itself '" + s.name + "'");
    f.networks.emplace(it.key(), std::move(s));
  }
  return f;
}

namespace {

// The key at which JSON text stops parsing ("networks.x.layers[0].weight[3][1]"), "" for none:
// a SAX pass that keeps the path to the current value.
class ErrorKey final : public nlohmann::json_sax<nlohmann::json> {
 public:
  std::string where, token;  // the key, and what the parser read last

  bool null() override { return Value(); }
  bool boolean(bool) override { return Value(); }
  bool number_integer(number_integer_t) override { return Value(); }
  bool number_unsigned(number_unsigned_t) override { return Value(); }
  bool number_float(number_float_t, const string_t&) override { return Value(); }
  bool string(string_t&) override { return Value(); }
  bool binary(binary_t&) override { return Value(); }
  bool start_object(std::size_t) override { return Open(false); }
  bool key(string_t& k) override {
    path_.back().name = k;
    return true;
  }
  bool end_object() override { return Close(); }
  bool start_array(std::size_t) override { return Open(true); }
  bool end_array() override { return Close(); }
  bool parse_error(std::size_t, const std::string& last, const nlohmann::detail::exception&) override {
    token = last;
    for (const Frame& f : path_)
      where += f.array ? "[" + std::to_string(f.index) + "]" : (where.empty() ? "" : ".") + f.name;
    return false;
  }

 private:
  struct Frame {
    bool array;
    std::size_t index = 0;
    std::string name;
  };
  bool Value() {
    if (!path_.empty() && path_.back().array) ++path_.back().index;
    return true;
  }
  bool Open(bool array) {
    path_.push_back({array, 0, ""});
    return true;
  }
  bool Close() {
    path_.pop_back();
    return Value();
  }
  std::vector<Frame> path_;
};

}  // namespace

PolicyFile ParsePolicyJson(const std::string& text, const std::string& source) {
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {  // parse_error, and out_of_range for a number like 1e400
    ErrorKey located;
    nlohmann::json::sax_parse(text, &located);
    const std::string at = located.where.empty() ? "" : "key '" + located.where + "': ";
    // 1e400, or the NaN / Infinity / nan Python's json writes for a non-finite float.
    const std::string& t = located.token;
    const bool nonfinite = e.id == 406 || (!t.empty() && std::string("NIi").find(t.back()) != std::string::npos) ||
                           (t.size() >= 2 && t.compare(t.size() - 2, 2, "na") == 0);
    throw InputError(source + ": " + at + "malformed JSON: " + e.what() +
                     (nonfinite ? " (JSON has no NaN or infinity: a non-finite number cannot be stored)" : ""));
  }
  return ParsePolicyFile(doc, source);
}

PolicyFile LoadPolicyFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open policy file");
  std::stringstream ss;
  ss << in.rdbuf();
  try {
    return ParsePolicyJson(ss.str(), path);
  } catch (const InputError&) {
    // The wrong kind of file: say which, and what takes it.
    const std::string kind = FileKind(path);
    if (kind.empty() || kind == kPolicyDocument) throw;
    throw InputError(path + ": this is " + kind + ", not a policy file (JSON, e.g. policy/networks/paper_ibvs.json, "
                     "or the policy.json an RL fine-tuning exports)" +
                     (kind == kScenarioDocument ? std::string("; `fly` and `batch` take scenario files") : std::string()));
  }
}

std::shared_ptr<const PolicyFile> LoadPolicyFileShared(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path p = fs::absolute(path, ec).lexically_normal();
  const auto size = fs::file_size(p, ec);
  const auto mtime = ec ? fs::file_time_type{} : fs::last_write_time(p, ec);
  if (ec) return std::make_shared<const PolicyFile>(LoadPolicyFile(path));  // reports the problem
  struct Entry {
    std::uintmax_t size;
    fs::file_time_type mtime;
    std::shared_ptr<const PolicyFile> file;
  };
  static std::mutex mu;
  static std::map<std::string, Entry> cache;
  std::lock_guard<std::mutex> lock(mu);
  auto it = cache.find(p.string());
  if (it != cache.end() && it->second.size == size && it->second.mtime == mtime) return it->second.file;
  auto file = std::make_shared<const PolicyFile>(LoadPolicyFile(path));
  cache[p.string()] = Entry{size, mtime, file};
  return file;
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
  double in[3] = {pbar_x, v_z_mps, c_z_m};
  const double vx = x_.Eval1(in);
  in[0] = pbar_y;
  const double vy = y_.Eval1(in);
  return {vx, vy};
}

}  // namespace isim::policy::method
