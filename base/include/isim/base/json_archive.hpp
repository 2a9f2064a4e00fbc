// JSON archives for config structs with `template <class A> void Serialize(A*)` (the protocol of
// isim/base/serialize.hpp; the overload set is isim/base/archive.hpp's, shared with the YAML
// archive). The policy file stores the fully resolved training config with these, so `verify`
// and `particle` rebuild exactly the problem a network was trained for.
//
// JsonReader rejects unknown keys, wrong types and values out of Bounds with
// isim::InputError "SOURCE: key 'a.b': message"; a missing key keeps the struct's default.
// JsonWriter emits every field.
#pragma once

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "isim/base/archive.hpp"
#include "isim/base/errors.hpp"
#include "isim/base/serialize.hpp"

namespace isim {

class JsonWriter : public ArchiveWriter<JsonWriter, nlohmann::json> {
 public:
  explicit JsonWriter(nlohmann::json* out) : out_(out) {}

  template <class T>
  static nlohmann::json WriteStruct(const T& value) {
    nlohmann::json j = nlohmann::json::object();
    JsonWriter w(&j);
    const_cast<T&>(value).Serialize(&w);  // Serialize only reads through a writer
    return j;
  }

  // The back-end primitives of ArchiveWriter.
  void Set(const char* name, nlohmann::json v) { (*out_)[name] = std::move(v); }
  template <class S>
  static nlohmann::json Scalar(const S& v) {
    return v;
  }
  // JSON has no NaN or infinity: a non-finite number is null (what nlohmann::json writes for
  // one anyway; null is what a reader reads back as NaN where the field's Bounds allow NaN).
  static nlohmann::json Scalar(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }
  static nlohmann::json Vector3(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
  static nlohmann::json Sequence(std::vector<nlohmann::json> items) {
    nlohmann::json a = nlohmann::json::array();
    for (auto& e : items) a.push_back(std::move(e));
    return a;
  }
  template <class T>
  static nlohmann::json Struct(const T& v) {
    return WriteStruct(v);
  }

 private:
  nlohmann::json* out_;
};

// Nodes are pointers into the document (no copies of sub-trees).
class JsonReader : public ArchiveReader<JsonReader, const nlohmann::json*> {
 public:
  using Node = const nlohmann::json*;
  static constexpr const char* kSequence = "an array";

  JsonReader(std::string source, const nlohmann::json* node, std::string path)
      : ArchiveReader(std::move(path)), source_(std::move(source)), node_(node) {}

  // Reads a whole struct from an object node (null: all defaults).
  template <class T>
  static void ReadStruct(const std::string& source, const nlohmann::json& node,
                         const std::string& path, T* value) {
    if (node.is_null()) return;
    if (!node.is_object()) throw InputError(source + ": key '" + path + "': expected an object");
    JsonReader r(source, &node, path);
    value->Serialize(&r);
    r.CheckNoUnknownKeys();
  }

  [[noreturn]] void Fail(Node, const std::string& key, const std::string& msg) const {
    throw InputError(source_ + ": key '" + key + "': " + msg);
  }

  // The back-end primitives of ArchiveReader.
  bool Child(const char* name, Node* out) const {
    auto it = node_->find(name);
    if (it == node_->end()) return false;
    *out = &*it;
    return true;
  }
  template <class F>
  void ForEachKey(F f) const {
    for (auto it = node_->begin(); it != node_->end(); ++it) f(it.key(), &*it);
  }
  static bool IsSequence(Node n) { return n->is_array(); }
  static std::size_t Size(Node n) { return n->size(); }
  static Node Element(Node n, std::size_t i) { return &(*n)[i]; }
  double ReadDouble(Node n, const std::string& key, const Bounds& b) const {
    if (n->is_null() && b.allow_nan) return std::numeric_limits<double>::quiet_NaN();
    if (!n->is_number()) Fail(n, key, "expected a number");
    const double v = n->get<double>();
    CheckBounds(n, key, v, b);
    return v;
  }
  long long ReadInteger(Node n, const std::string& key, const Bounds& b) const {
    if (!n->is_number_integer()) Fail(n, key, "expected an integer");
    const long long v = n->get<long long>();
    CheckBounds(n, key, static_cast<double>(v), b);
    return v;
  }
  unsigned long long ReadUnsigned(Node n, const std::string& key, const Bounds& b) const {
    if (!n->is_number_unsigned()) Fail(n, key, "expected a non-negative integer");
    const unsigned long long v = n->get<unsigned long long>();
    CheckBounds(n, key, static_cast<double>(v), b);
    return v;
  }
  bool ReadBool(Node n, const std::string& key) const {
    if (!n->is_boolean()) Fail(n, key, "expected true or false");
    return n->get<bool>();
  }
  std::string ReadString(Node n, const std::string& key) const {
    if (!n->is_string()) Fail(n, key, "expected a string");
    return n->get<std::string>();
  }
  template <class T>
  void ReadStruct(Node n, const std::string& key, T* v) const {
    ReadStruct(source_, *n, key, v);
  }

 private:
  void CheckBounds(Node n, const std::string& key, double v, const Bounds& b) const {
    if (const std::string why = b.Violation(v); !why.empty()) Fail(n, key, why);
  }

  std::string source_;
  const nlohmann::json* node_;
};

template <class T>
nlohmann::json ToJson(const T& value) {
  return JsonWriter::WriteStruct(value);
}

template <class T>
T FromJson(const nlohmann::json& node, const std::string& source) {
  T value{};
  JsonReader::ReadStruct(source, node, "", &value);
  return value;
}

}  // namespace isim
