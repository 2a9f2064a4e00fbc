// YAML archives for config structs that expose `template <class A> void Serialize(A*)`
// (see isim/base/serialize.hpp; the overload set is isim/base/archive.hpp's). The reader rejects unknown keys, wrong types and values out of
// Bounds with InputError "FILE:LINE:COL: key 'a.b.c': message"; a missing key keeps the
// struct's default. The writer emits every field, so a resolved config holds all defaults.
#pragma once

#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include <Eigen/Core>
#include <yaml-cpp/yaml.h>

#include "isim/base/archive.hpp"
#include "isim/base/errors.hpp"
#include "isim/base/serialize.hpp"

namespace isim {

// Location prefix "file:line:col" for a node (yaml-cpp marks are 0-based).
std::string Where(const std::string& file, const YAML::Node& node);

class YamlReader : public ArchiveReader<YamlReader, YAML::Node> {
 public:
  static constexpr const char* kSequence = "a sequence";

  YamlReader(std::string file, YAML::Node node, std::string path)
      : ArchiveReader(std::move(path)), file_(std::move(file)), node_(std::move(node)) {}

  // Reads a whole struct from `node` (a mapping, or null for all defaults).
  template <class T>
  static void ReadStruct(const std::string& file, const YAML::Node& node, const std::string& path,
                         T* value) {
    if (node && !node.IsNull() && !node.IsMap())
      throw InputError(Where(file, node) + ": key '" + path + "': expected a mapping");
    YamlReader r(file, node, path);
    value->Serialize(&r);
    r.CheckNoUnknownKeys();
  }

  [[noreturn]] void Fail(const YAML::Node& n, const std::string& key, const std::string& msg) const {
    throw InputError(Where(file_, n) + ": key '" + key + "': " + msg);
  }

  // The back-end primitives of ArchiveReader.
  bool Child(const char* name, YAML::Node* out) const {
    if (!node_ || !node_.IsMap()) return false;
    YAML::Node child = node_[name];
    if (!child) return false;
    *out = child;
    return true;
  }
  template <class F>
  void ForEachKey(F f) const {
    if (!node_ || !node_.IsMap()) return;
    for (const auto& kv : node_) f(kv.first.Scalar(), kv.first);
  }
  static bool IsSequence(const YAML::Node& n) { return n.IsSequence(); }
  static std::size_t Size(const YAML::Node& n) { return n.size(); }
  static YAML::Node Element(const YAML::Node& n, std::size_t i) { return n[i]; }
  double ReadDouble(const YAML::Node& n, const std::string& key, const Bounds& b) const;
  long long ReadInteger(const YAML::Node& n, const std::string& key, const Bounds& b) const;
  unsigned long long ReadUnsigned(const YAML::Node& n, const std::string& key, const Bounds& b) const;
  bool ReadBool(const YAML::Node& n, const std::string& key) const;
  std::string ReadString(const YAML::Node& n, const std::string& key) const;
  template <class T>
  void ReadStruct(const YAML::Node& n, const std::string& key, T* v) const {
    ReadStruct(file_, n, key, v);
  }

 private:
  std::string file_;
  YAML::Node node_;
};

class YamlWriter : public ArchiveWriter<YamlWriter, YAML::Node> {
 public:
  explicit YamlWriter(YAML::Node* out) : out_(out) {}

  template <class T>
  static YAML::Node WriteStruct(const T& value) {
    YAML::Node n(YAML::NodeType::Map);
    YamlWriter w(&n);
    const_cast<T&>(value).Serialize(&w);  // Serialize only reads through the writer
    return n;
  }

  // The back-end primitives of ArchiveWriter.
  void Set(const char* name, const YAML::Node& v) { (*out_)[name] = v; }
  static YAML::Node Scalar(double v);
  static YAML::Node Scalar(long long v) { return YAML::Node(v); }
  static YAML::Node Scalar(unsigned long long v) { return YAML::Node(v); }
  static YAML::Node Scalar(bool v) { return YAML::Node(v); }
  static YAML::Node Scalar(const std::string& v) { return YAML::Node(v); }
  static YAML::Node Vector3(const Eigen::Vector3d& v);
  static YAML::Node Sequence(std::vector<YAML::Node> items) {
    YAML::Node n(YAML::NodeType::Sequence);
    for (auto& e : items) n.push_back(e);
    return n;
  }
  template <class T>
  static YAML::Node Struct(const T& v) {
    return WriteStruct(v);
  }

 private:
  YAML::Node* out_;
};

// Parses a YAML file (InputError naming the path when missing or malformed).
YAML::Node LoadYamlNode(const std::string& path);
// Parses YAML text; `path` names it in errors (InputError "path:line:col: YAML syntax error").
YAML::Node ParseYamlText(const std::string& text, const std::string& path);

// The kinds of InterceptSim document, told apart by their top-level keys, for the messages that
// say a command was given the wrong kind of file.
inline constexpr const char* kScenarioDocument = "a scenario file (YAML)";
inline constexpr const char* kPolicyDocument = "a policy file (JSON)";
inline constexpr const char* kTrainingDocument = "a training config (YAML)";
// Which of them `root` is ("" for none of them).
std::string DocumentKind(const YAML::Node& root);
// The same for the file at `path` (read and parsed; JSON is YAML), "a folder" for a directory,
// "" when it cannot be read or parsed. Never throws.
std::string FileKind(const std::string& path);

// Reads T from a node that came from `file`.
template <class T>
T FromYamlNode(const YAML::Node& node, const std::string& file) {
  T value{};
  YamlReader::ReadStruct(file, node, "", &value);
  return value;
}

// Reads T from a YAML file.
template <class T>
T LoadYamlFile(const std::string& path) {
  return FromYamlNode<T>(LoadYamlNode(path), path);
}

template <class T>
YAML::Node ToYamlNode(const T& value) {
  return YamlWriter::WriteStruct(value);
}

// Emits a node as block-style YAML text (round-trips doubles exactly).
std::string EmitYaml(const YAML::Node& node);

template <class T>
std::string ToYamlString(const T& value) {
  return EmitYaml(ToYamlNode(value));
}

}  // namespace isim
