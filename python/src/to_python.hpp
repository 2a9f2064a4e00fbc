// The one way C++ results reach Python: a JSON document (nlohmann::json, e.g. a result struct's
// Serialize through JsonWriter) converted to Python objects directly, as json.loads of its text
// would give them (objects to dicts with sorted keys, non-finite numbers to None).
#pragma once

#include <pybind11/pybind11.h>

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
