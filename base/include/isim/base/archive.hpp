// The one overload set of the config archives (conventions #6): how each field type of a config
// struct with `template <class A> void Serialize(A*)` is read from and written to a document
// tree. The YAML archive (yaml_archive.hpp) and the JSON archive (json_archive.hpp) are back-ends
// of these two templates; they supply only the document's primitives.
//
// A reader back-end `R : ArchiveReader<R, Node>` supplies, for its node type:
//   bool Child(const char* name, Node* out) const   this mapping's child `name`, if present
//   template <class F> void ForEachKey(F f) const    f(key, key_node) for each key of this mapping
//   static bool IsSequence(const Node&); static std::size_t Size(const Node&);
//   static Node Element(const Node&, std::size_t)
//   double ReadDouble(const Node&, key, Bounds) const; long long ReadInteger(...) const;
//   unsigned long long ReadUnsigned(...) const; bool ReadBool(n, key) const;
//   std::string ReadString(n, key) const
//   [[noreturn]] void Fail(const Node&, key, msg) const
//   template <class T> void ReadStruct(const Node&, key, T*) const   a nested struct
//   static constexpr const char* kSequence = "a sequence" or "an array"   (for messages)
// A writer back-end `W : ArchiveWriter<W, Node>` supplies static Node Scalar(v) for double, long
// long, unsigned long long, bool and std::string, Node Sequence(std::vector<Node>), Node
// Vector3(const Eigen::Vector3d&), and Node Struct(const T&); and void Set(name, Node).
#pragma once

#include <cstddef>
#include <set>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "isim/base/errors.hpp"
#include "isim/base/serialize.hpp"

namespace isim {

// The key of `known` closest to `key` in edit distance (insertions, deletions, substitutions and
// swaps of neighbours, case-insensitive), when close enough to be a slip of the keyboard: at most
// one edit per three characters (at least one); "" otherwise.
std::string NearestKey(const std::string& key, const std::vector<std::string>& known);

template <class Derived, class Node>
class ArchiveReader {
 public:
  explicit ArchiveReader(std::string path) : path_(std::move(path)) {}

  // Reads `value` from this mapping's child `name` when present.
  template <class T>
  void Visit(const char* name, T* value, const Bounds& bounds = Bounds::Any()) {
    seen_.insert(name);
    Node child{};
    if (!self().Child(name, &child)) return;
    Read(child, Key(name), value, bounds);
  }

  // Marks a key as handled elsewhere (it is not an unknown key).
  void Ignore(const char* name) { seen_.insert(name); }

  // Reads a string that must be one of `choices`.
  void VisitChoice(const char* name, std::string* value, const std::vector<std::string>& choices) {
    seen_.insert(name);
    Node child{};
    if (!self().Child(name, &child)) return;
    const std::string s = self().ReadString(child, Key(name));
    for (const auto& c : choices)
      if (c == s) {
        *value = s;
        return;
      }
    self().Fail(child, Key(name), "'" + s + "' is not one of: " + Join(choices));
  }

  // Throws for any key of this mapping that no Visit named, suggesting the nearest known key.
  void CheckNoUnknownKeys() const {
    self().ForEachKey([this](const std::string& k, const Node& key_node) {
      if (seen_.count(k)) return;
      const std::string near = NearestKey(k, {seen_.begin(), seen_.end()});
      self().Fail(key_node, Key(k.c_str()),
                  "unknown key (" + (near.empty() ? std::string() : "did you mean '" + near + "'? ") +
                      "known keys here: " + Join({seen_.begin(), seen_.end()}) + ")");
    });
  }

 protected:
  std::string Key(const char* name) const { return path_.empty() ? name : path_ + "." + name; }
  const std::string& path() const { return path_; }

 private:
  const Derived& self() const { return static_cast<const Derived&>(*this); }

  static std::string Join(const std::vector<std::string>& items) {
    std::string list;
    for (const auto& s : items) list += (list.empty() ? "" : ", ") + s;
    return list;
  }

  void Read(const Node& n, const std::string& key, double* v, const Bounds& b) const {
    *v = self().ReadDouble(n, key, b);
  }
  void Read(const Node& n, const std::string& key, int* v, const Bounds& b) const {
    *v = static_cast<int>(self().ReadInteger(n, key, b));
  }
  void Read(const Node& n, const std::string& key, long long* v, const Bounds& b) const {
    *v = self().ReadInteger(n, key, b);
  }
  void Read(const Node& n, const std::string& key, long* v, const Bounds& b) const {
    *v = static_cast<long>(self().ReadInteger(n, key, b));
  }
  void Read(const Node& n, const std::string& key, unsigned long long* v, const Bounds& b) const {
    *v = self().ReadUnsigned(n, key, b);
  }
  void Read(const Node& n, const std::string& key, unsigned long* v, const Bounds& b) const {
    *v = static_cast<unsigned long>(self().ReadUnsigned(n, key, b));
  }
  void Read(const Node& n, const std::string& key, bool* v, const Bounds&) const {
    *v = self().ReadBool(n, key);
  }
  void Read(const Node& n, const std::string& key, std::string* v, const Bounds&) const {
    *v = self().ReadString(n, key);
  }
  void Read(const Node& n, const std::string& key, Eigen::Vector3d* v, const Bounds& b) const {
    if (!Derived::IsSequence(n) || Derived::Size(n) != 3)
      self().Fail(n, key, std::string("expected ") + Derived::kSequence + " of 3 numbers");
    for (int i = 0; i < 3; ++i)
      (*v)[i] = self().ReadDouble(Derived::Element(n, i), key + "[" + std::to_string(i) + "]", b);
  }
  void Read(const Node& n, const std::string& key, Eigen::Vector2d* v, const Bounds& b) const {
    if (!Derived::IsSequence(n) || Derived::Size(n) != 2)
      self().Fail(n, key, std::string("expected ") + Derived::kSequence + " of 2 numbers");
    for (int i = 0; i < 2; ++i)
      (*v)[i] = self().ReadDouble(Derived::Element(n, i), key + "[" + std::to_string(i) + "]", b);
  }
  template <class E>
  void Read(const Node& n, const std::string& key, std::vector<E>* v, const Bounds& b) const {
    if (!Derived::IsSequence(n)) self().Fail(n, key, std::string("expected ") + Derived::kSequence);
    v->clear();
    for (std::size_t i = 0; i < Derived::Size(n); ++i) {
      E e{};
      Read(Derived::Element(n, i), key + "[" + std::to_string(i) + "]", &e, b);
      v->push_back(std::move(e));
    }
  }
  template <class T, class = std::enable_if_t<std::is_class_v<T>>,
            class = decltype(std::declval<T&>().Serialize(static_cast<Derived*>(nullptr)))>
  void Read(const Node& n, const std::string& key, T* v, const Bounds&) const {
    self().ReadStruct(n, key, v);
  }

  std::string path_;
  std::set<std::string> seen_;
};

template <class Derived, class Node>
class ArchiveWriter {
 public:
  template <class T>
  void Visit(const char* name, const T* value, const Bounds& = Bounds::Any()) {
    static_cast<Derived*>(this)->Set(name, Write(*value));
  }
  template <class T>
  void Visit(const char* name, T* value, const Bounds& b = Bounds::Any()) {
    Visit(name, static_cast<const T*>(value), b);
  }
  void VisitChoice(const char* name, std::string* value, const std::vector<std::string>&) {
    static_cast<Derived*>(this)->Set(name, Derived::Scalar(*value));
  }
  void Ignore(const char*) {}

 private:
  static Node Write(double v) { return Derived::Scalar(v); }
  static Node Write(int v) { return Derived::Scalar(static_cast<long long>(v)); }
  static Node Write(long long v) { return Derived::Scalar(v); }
  static Node Write(long v) { return Derived::Scalar(static_cast<long long>(v)); }
  static Node Write(unsigned long long v) { return Derived::Scalar(v); }
  static Node Write(unsigned long v) { return Derived::Scalar(static_cast<unsigned long long>(v)); }
  static Node Write(bool v) { return Derived::Scalar(v); }
  static Node Write(const std::string& v) { return Derived::Scalar(v); }
  static Node Write(const Eigen::Vector3d& v) { return Derived::Vector3(v); }
  static Node Write(const Eigen::Vector2d& v) { return Derived::Sequence({Derived::Scalar(v.x()), Derived::Scalar(v.y())}); }
  template <class E>
  static Node Write(const std::vector<E>& v) {
    std::vector<Node> items;
    for (const auto& e : v) items.push_back(Write(e));
    return Derived::Sequence(std::move(items));
  }
  template <class T, class = std::enable_if_t<std::is_class_v<T>>,
            class = decltype(std::declval<T&>().Serialize(static_cast<Derived*>(nullptr)))>
  static Node Write(const T& v) {
    return Derived::Struct(v);
  }
};

}  // namespace isim
