#include "isim/base/yaml_archive.hpp"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iomanip>
#include <limits>

namespace isim {

std::string Where(const std::string& file, const YAML::Node& node) {
  const YAML::Mark m = node.Mark();
  if (m.line < 0) return file;
  return file + ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1);
}


namespace {
// Scalars as YAML wrote them; yaml-cpp accepts e.g. "1.5" for an int, so parse strictly here.
std::string ScalarText(const YamlReader& r, const YAML::Node& n, const std::string& key) {
  if (!n.IsScalar()) r.Fail(n, key, "expected a scalar");
  return n.Scalar();
}
}  // namespace

double YamlReader::ReadDouble(const YAML::Node& n, const std::string& key, const Bounds& b) const {
  const std::string s = ScalarText(*this, n, key);
  double v = 0;
  if (s == ".nan" || s == ".NaN" || s == "nan") {
    v = std::numeric_limits<double>::quiet_NaN();
  } else if (s == ".inf" || s == "inf" || s == "+.inf") {
    v = std::numeric_limits<double>::infinity();
  } else if (s == "-.inf" || s == "-inf") {
    v = -std::numeric_limits<double>::infinity();
  } else {
    char* end = nullptr;
    errno = 0;
    v = std::strtod(s.c_str(), &end);
    if (s.empty() || end != s.c_str() + s.size() || errno == ERANGE)
      Fail(n, key, "expected a number, got '" + s + "'");
  }
  if (const std::string why = b.Violation(v, s); !why.empty()) Fail(n, key, why);
  return v;
}

long long YamlReader::ReadInteger(const YAML::Node& n, const std::string& key, const Bounds& b) const {
  const std::string s = ScalarText(*this, n, key);
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(s.c_str(), &end, 10);
  if (s.empty() || end != s.c_str() + s.size() || errno == ERANGE)
    Fail(n, key, "expected an integer, got '" + s + "'");
  if (const std::string why = b.Violation(static_cast<double>(v), s); !why.empty()) Fail(n, key, why);
  return v;
}

unsigned long long YamlReader::ReadUnsigned(const YAML::Node& n, const std::string& key,
                                            const Bounds& b) const {
  const std::string s = ScalarText(*this, n, key);
  if (!s.empty() && s[0] == '-') Fail(n, key, "expected a non-negative integer, got '" + s + "'");
  char* end = nullptr;
  errno = 0;
  const unsigned long long v = std::strtoull(s.c_str(), &end, 10);
  if (s.empty() || end != s.c_str() + s.size() || errno == ERANGE)
    Fail(n, key, "expected a non-negative integer, got '" + s + "'");
  if (const std::string why = b.Violation(static_cast<double>(v), s); !why.empty()) Fail(n, key, why);
  return v;
}

bool YamlReader::ReadBool(const YAML::Node& n, const std::string& key) const {
  const std::string s = ScalarText(*this, n, key);
  if (s == "true" || s == "True" || s == "TRUE" || s == "yes" || s == "on") return true;
  if (s == "false" || s == "False" || s == "FALSE" || s == "no" || s == "off") return false;
  Fail(n, key, "expected true or false, got '" + s + "'");
}

std::string YamlReader::ReadString(const YAML::Node& n, const std::string& key) const {
  return ScalarText(*this, n, key);
}

YAML::Node YamlWriter::Scalar(double v) {
  if (std::isnan(v)) return YAML::Node(".nan");
  if (std::isinf(v)) return YAML::Node(v > 0 ? ".inf" : "-.inf");
  // Shortest text that reads back to the same double.
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  YAML::Node n;
  n = std::string(buf, res.ptr);
  return n;
}

YAML::Node YamlWriter::Vector3(const Eigen::Vector3d& v) {
  YAML::Node n(YAML::NodeType::Sequence);
  for (int i = 0; i < 3; ++i) n.push_back(Scalar(v[i]));
  n.SetStyle(YAML::EmitterStyle::Flow);
  return n;
}

YAML::Node LoadYamlNode(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw InputError(path + ": is a folder, not a file");
  if (!std::filesystem::is_regular_file(path, ec))
    throw InputError(path + ": file not found");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot read file");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw InputError(path + ": cannot read file");
  return ParseYamlText(text.str(), path);
}

YAML::Node ParseYamlText(const std::string& text, const std::string& path) {
  try {
    return YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw InputError(path + ":" + std::to_string(e.mark.line + 1) + ":" +
                     std::to_string(e.mark.column + 1) + ": YAML syntax error: " + e.msg);
  }
}

std::string DocumentKind(const YAML::Node& root) {
  if (!root.IsMap()) return "";
  if (root["format"] && root["format"].IsScalar() && root["format"].Scalar() == "interceptsim.mlp_policy")
    return kPolicyDocument;
  if (root["vehicle"]) return kScenarioDocument;
  if (root["problem"] && root["training"]) return kTrainingDocument;
  return "";
}

std::string FileKind(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) return "a folder";
  try {
    return DocumentKind(LoadYamlNode(path));
  } catch (const std::exception&) {
    return "";
  }
}

std::string EmitYaml(const YAML::Node& node) {
  YAML::Emitter e;
  e << node;
  return std::string(e.c_str()) + "\n";
}

}  // namespace isim
