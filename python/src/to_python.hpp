// The one way C++ results reach Python: a JSON document (nlohmann::json, e.g. a result struct's
// Serialize through JsonWriter) converted to Python objects directly, as json.loads of its text
// would give them (objects to dicts with sorted keys, non-finite numbers to None).
#pragma once

#include <pybind11/pybind11.h>

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "isim/base/json_archive.hpp"

namespace isim::python {

pybind11::object ToPython(const nlohmann::json& j);

// A struct with a Serialize, as a dict.
template <class T>
pybind11::dict ToPythonDict(const T& value) {
  return ToPython(JsonWriter::WriteStruct(value));
}

}  // namespace isim::python

namespace isim::python {

// Gymnasium's vector info layout (gymnasium/vector/vector_env.py, VectorEnv._add_info): the
// infos of N environments as one dict with, per key, an array over the environments and a bool
// mask "_key" of the environments whose info has it. An array's dtype is the one _add_info
// gives the key's value: float64 for a double, int64 for an int, bool, object (None where
// absent) for a string, and uint64 for an unsigned (a seed: 64 bits, past int64). Add() and the
// Visit calls of a struct's Serialize are plain C++ (no GIL); Finish() needs the GIL.
class BatchInfoWriter {
 public:
  explicit BatchInfoWriter(int num_envs) : n_(num_envs) {}

  template <class T>
  void Add(int env, const T& value) {
    env_ = env;
    const_cast<T&>(value).Serialize(this);  // Serialize only reads through a writer
  }
  bool empty() const { return columns_.empty(); }
  pybind11::dict Finish() const;

  // The archive's primitives (what a Serialize calls).
  template <class T, class... Bounds>
  void Visit(const char* name, T* value, const Bounds&...) {
    Put(name, *value);
  }
  void VisitChoice(const char* name, std::string* value, const std::vector<std::string>&) { Put(name, *value); }

 private:
  enum class Kind { kFloat, kInt, kUInt, kBool, kString };
  struct Column {
    std::string name;
    Kind kind;
    std::vector<double> f;
    std::vector<long long> i;
    std::vector<unsigned long long> u;
    std::vector<std::string> s;
    std::vector<bool> mask;
  };
  Column& Get(const char* name, Kind kind);
  void Put(const char* name, double v) { Get(name, Kind::kFloat).f[env_] = v; }
  void Put(const char* name, int v) { Get(name, Kind::kInt).i[env_] = v; }
  void Put(const char* name, long long v) { Get(name, Kind::kInt).i[env_] = v; }
  void Put(const char* name, unsigned long long v) { Get(name, Kind::kUInt).u[env_] = v; }
  void Put(const char* name, unsigned long v) { Get(name, Kind::kUInt).u[env_] = v; }
  void Put(const char* name, bool v) { Get(name, Kind::kBool).i[env_] = v; }
  void Put(const char* name, const std::string& v) { Get(name, Kind::kString).s[env_] = v; }

  int n_;
  int env_ = 0;
  std::vector<Column> columns_;  // in the order the keys were first seen
};

}  // namespace isim::python
