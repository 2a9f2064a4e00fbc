// YAML archives for config structs that expose `template <class A> void Serialize(A*)`
// (see isim/sim/serialize.hpp). The reader rejects unknown keys, wrong types and values out of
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

#include "isim/sim/errors.hpp"
#include "isim/sim/serialize.hpp"

namespace isim::scenarios {

// Location prefix "file:line:col" for a node (yaml-cpp marks are 0-based).
std::string Where(const std::string& file, const YAML::Node& node);

namespace detail {

// Formats a Bounds for an error message, e.g. "(0, inf)" or "[0.05, 0.9]".
std::string Describe(const Bounds& b);

}  // namespace detail

class YamlReader {
 public:
  YamlReader(std::string file, YAML::Node node, std::string path)
      : file_(std::move(file)), node_(std::move(node)), path_(std::move(path)) {}

  // Reads `value` from this mapping's child `name` when present.
  template <class T>
  void Visit(const char* name, T* value, const Bounds& bounds = Bounds::Any()) {
    seen_.insert(name);
    if (!node_ || !node_.IsMap()) return;
    YAML::Node child = node_[name];
    if (!child) return;
    Read(child, Key(name), value, bounds);
  }

  // Marks a key as handled elsewhere (it is not an unknown key).
  void Ignore(const char* name) { seen_.insert(name); }

  // Reads a string that must be one of `choices`.
  void VisitChoice(const char* name, std::string* value, const std::vector<std::string>& choices);

  // Throws for any key of this mapping that no Visit named.
  void CheckNoUnknownKeys() const;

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

 private:
  std::string Key(const char* name) const { return path_.empty() ? name : path_ + "." + name; }

  double ReadDouble(const YAML::Node& n, const std::string& key, const Bounds& b) const;
  long long ReadInteger(const YAML::Node& n, const std::string& key, const Bounds& b) const;
  void Read(const YAML::Node& n, const std::string& key, double* v, const Bounds& b) const {
    *v = ReadDouble(n, key, b);
  }
  void Read(const YAML::Node& n, const std::string& key, int* v, const Bounds& b) const {
    *v = static_cast<int>(ReadInteger(n, key, b));
  }
  void Read(const YAML::Node& n, const std::string& key, long long* v, const Bounds& b) const {
    *v = ReadInteger(n, key, b);
  }
  void Read(const YAML::Node& n, const std::string& key, unsigned long long* v, const Bounds& b) const;
  void Read(const YAML::Node& n, const std::string& key, bool* v, const Bounds&) const;
  void Read(const YAML::Node& n, const std::string& key, std::string* v, const Bounds&) const;
  void Read(const YAML::Node& n, const std::string& key, Eigen::Vector3d* v, const Bounds& b) const;
  template <class E>
  void Read(const YAML::Node& n, const std::string& key, std::vector<E>* v, const Bounds& b) const {
    if (!n.IsSequence()) Fail(n, key, "expected a sequence");
    v->clear();
    for (std::size_t i = 0; i < n.size(); ++i) {
      E e{};
      Read(n[i], key + "[" + std::to_string(i) + "]", &e, b);
      v->push_back(std::move(e));
    }
  }
  template <class T, class = std::enable_if_t<std::is_class_v<T>>,
            class = decltype(std::declval<T&>().Serialize(static_cast<YamlReader*>(nullptr)))>
  void Read(const YAML::Node& n, const std::string& key, T* v, const Bounds&) const {
    ReadStruct(file_, n, key, v);
  }

  std::string file_;
  YAML::Node node_;
  std::string path_;
  std::set<std::string> seen_;
};

class YamlWriter {
 public:
  explicit YamlWriter(YAML::Node* out) : out_(out) {}

  template <class T>
  void Visit(const char* name, const T* value, const Bounds& = Bounds::Any()) {
    (*out_)[name] = Write(*value);
  }
  template <class T>
  void Visit(const char* name, T* value, const Bounds& b = Bounds::Any()) {
    Visit(name, static_cast<const T*>(value), b);
  }
  void VisitChoice(const char* name, std::string* value, const std::vector<std::string>&) {
    (*out_)[name] = *value;
  }
  void Ignore(const char*) {}

  template <class T>
  static YAML::Node WriteStruct(const T& value) {
    YAML::Node n(YAML::NodeType::Map);
    YamlWriter w(&n);
    const_cast<T&>(value).Serialize(&w);  // Serialize only reads through the writer
    return n;
  }

 private:
  static YAML::Node Write(double v);
  static YAML::Node Write(int v) { return YAML::Node(v); }
  static YAML::Node Write(long long v) { return YAML::Node(v); }
  static YAML::Node Write(unsigned long long v) { return YAML::Node(v); }
  static YAML::Node Write(bool v) { return YAML::Node(v); }
  static YAML::Node Write(const std::string& v) { return YAML::Node(v); }
  static YAML::Node Write(const Eigen::Vector3d& v);
  template <class E>
  static YAML::Node Write(const std::vector<E>& v) {
    YAML::Node n(YAML::NodeType::Sequence);
    for (const auto& e : v) n.push_back(Write(e));
    return n;
  }
  template <class T, class = std::enable_if_t<std::is_class_v<T>>,
            class = decltype(std::declval<T&>().Serialize(static_cast<YamlWriter*>(nullptr)))>
  static YAML::Node Write(const T& v) {
    return WriteStruct(v);
  }

  YAML::Node* out_;
};

// Parses a YAML file (InputError naming the path when missing or malformed).
YAML::Node LoadYamlNode(const std::string& path);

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

}  // namespace isim::scenarios
