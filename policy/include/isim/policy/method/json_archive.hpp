// JSON archives for config structs with `template <class A> void Serialize(A*)` (the protocol of
// isim/sim/serialize.hpp). The policy file stores the fully resolved training config with these,
// so `verify` and `particle` rebuild exactly the problem a network was trained for.
//
// JsonReader rejects unknown keys, wrong types and values out of Bounds with
// isim::InputError "SOURCE: key 'a.b': message"; a missing key keeps the struct's default.
// JsonWriter emits every field.
#pragma once

#include <set>
#include <string>
#include <type_traits>
#include <vector>

#include <nlohmann/json.hpp>

#include "isim/sim/errors.hpp"
#include "isim/sim/serialize.hpp"

namespace isim::policy::method {

class JsonWriter {
 public:
  explicit JsonWriter(nlohmann::json* out) : out_(out) {}

  template <class T>
  void Visit(const char* name, T* value, const Bounds& = Bounds::Any()) {
    (*out_)[name] = Write(*value);
  }
  void VisitChoice(const char* name, std::string* value, const std::vector<std::string>&) {
    (*out_)[name] = *value;
  }

  template <class T>
  static nlohmann::json WriteStruct(const T& value) {
    nlohmann::json j = nlohmann::json::object();
    JsonWriter w(&j);
    const_cast<T&>(value).Serialize(&w);  // Serialize only reads through a writer
    return j;
  }

 private:
  static nlohmann::json Write(double v) { return v; }
  static nlohmann::json Write(int v) { return v; }
  static nlohmann::json Write(bool v) { return v; }
  static nlohmann::json Write(const std::string& v) { return v; }
  template <class E>
  static nlohmann::json Write(const std::vector<E>& v) {
    nlohmann::json a = nlohmann::json::array();
    for (const auto& e : v) a.push_back(Write(e));
    return a;
  }
  template <class T, class = std::enable_if_t<std::is_class_v<T>>,
            class = decltype(std::declval<T&>().Serialize(static_cast<JsonWriter*>(nullptr)))>
  static nlohmann::json Write(const T& v) {
    return WriteStruct(v);
  }

  nlohmann::json* out_;
};

class JsonReader {
 public:
  JsonReader(std::string source, const nlohmann::json* node, std::string path)
      : source_(std::move(source)), node_(node), path_(std::move(path)) {}

  template <class T>
  void Visit(const char* name, T* value, const Bounds& bounds = Bounds::Any()) {
    seen_.insert(name);
    auto it = node_->find(name);
    if (it == node_->end()) return;
    Read(*it, Key(name), value, bounds);
  }

  void VisitChoice(const char* name, std::string* value, const std::vector<std::string>& choices) {
    seen_.insert(name);
    auto it = node_->find(name);
    if (it == node_->end()) return;
    std::string v;
    Read(*it, Key(name), &v, Bounds::Any());
    for (const auto& c : choices)
      if (c == v) {
        *value = v;
        return;
      }
    std::string list;
    for (const auto& c : choices) list += (list.empty() ? "" : ", ") + c;
    Fail(Key(name), "'" + v + "' is not one of {" + list + "}");
  }

  // Reads a whole struct from an object node.
  template <class T>
  static void ReadStruct(const std::string& source, const nlohmann::json& node,
                         const std::string& path, T* value) {
    if (node.is_null()) return;
    if (!node.is_object())
      throw InputError(source + ": key '" + path + "': expected an object");
    JsonReader r(source, &node, path);
    value->Serialize(&r);
    for (auto it = node.begin(); it != node.end(); ++it)
      if (!r.seen_.count(it.key()))
        throw InputError(source + ": key '" + r.Key(it.key().c_str()) + "': unknown key");
  }

 private:
  std::string Key(const char* name) const { return path_.empty() ? name : path_ + "." + name; }
  [[noreturn]] void Fail(const std::string& key, const std::string& msg) const {
    throw InputError(source_ + ": key '" + key + "': " + msg);
  }
  void CheckBounds(const std::string& key, double v, const Bounds& b) const {
    if (!b.Contains(v)) Fail(key, "value " + std::to_string(v) + " out of range");
  }
  void Read(const nlohmann::json& n, const std::string& key, double* v, const Bounds& b) const {
    if (!n.is_number()) Fail(key, "expected a number");
    *v = n.get<double>();
    CheckBounds(key, *v, b);
  }
  void Read(const nlohmann::json& n, const std::string& key, int* v, const Bounds& b) const {
    if (!n.is_number_integer()) Fail(key, "expected an integer");
    *v = n.get<int>();
    CheckBounds(key, *v, b);
  }
  void Read(const nlohmann::json& n, const std::string& key, bool* v, const Bounds&) const {
    if (!n.is_boolean()) Fail(key, "expected true or false");
    *v = n.get<bool>();
  }
  void Read(const nlohmann::json& n, const std::string& key, std::string* v, const Bounds&) const {
    if (!n.is_string()) Fail(key, "expected a string");
    *v = n.get<std::string>();
  }
  template <class E>
  void Read(const nlohmann::json& n, const std::string& key, std::vector<E>* v,
            const Bounds& b) const {
    if (!n.is_array()) Fail(key, "expected an array");
    v->clear();
    for (std::size_t i = 0; i < n.size(); ++i) {
      E e{};
      Read(n[i], key + "[" + std::to_string(i) + "]", &e, b);
      v->push_back(std::move(e));
    }
  }
  template <class T, class = std::enable_if_t<std::is_class_v<T>>,
            class = decltype(std::declval<T&>().Serialize(static_cast<JsonReader*>(nullptr)))>
  void Read(const nlohmann::json& n, const std::string& key, T* v, const Bounds&) const {
    ReadStruct(source_, n, key, v);
  }

  std::string source_;
  const nlohmann::json* node_;
  std::string path_;
  std::set<std::string> seen_;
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

}  // namespace isim::policy::method
