#include "to_python.hpp"

#include <pybind11/numpy.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>

namespace py = pybind11;
using namespace pybind11::literals;

namespace isim::python {

py::object ToPython(const nlohmann::json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::null:
    case nlohmann::json::value_t::discarded:
      return py::none();
    case nlohmann::json::value_t::boolean:
      return py::bool_(j.get<bool>());
    case nlohmann::json::value_t::number_integer:
      return py::int_(j.get<long long>());
    case nlohmann::json::value_t::number_unsigned:
      return py::int_(j.get<unsigned long long>());
    case nlohmann::json::value_t::number_float: {
      const double v = j.get<double>();
      return std::isfinite(v) ? py::object(py::float_(v)) : py::object(py::none());
    }
    case nlohmann::json::value_t::string:
      return py::str(j.get_ref<const std::string&>());
    case nlohmann::json::value_t::array: {
      py::list l;
      for (const auto& e : j) l.append(ToPython(e));
      return std::move(l);
    }
    case nlohmann::json::value_t::object: {
      py::dict d;
      for (auto it = j.begin(); it != j.end(); ++it) d[py::str(it.key())] = ToPython(it.value());
      return std::move(d);
    }
    case nlohmann::json::value_t::binary:
      break;
  }
  throw std::runtime_error("ToPython: a JSON binary value has no Python form");
}

}  // namespace isim::python

namespace isim::python {

BatchInfoWriter::Column& BatchInfoWriter::Get(const char* name, Kind kind) {
  for (Column& c : columns_)
    if (c.name == name) {
      if (c.kind != kind) throw std::logic_error(std::string("BatchInfoWriter: key '") + name + "' changed type");
      c.mask[env_] = true;
      return c;
    }
  Column c;
  c.name = name;
  c.kind = kind;
  c.mask.assign(n_, false);
  c.mask[env_] = true;
  switch (kind) {
    case Kind::kFloat: c.f.assign(n_, 0.0); break;
    case Kind::kInt:
    case Kind::kBool: c.i.assign(n_, 0); break;
    case Kind::kUInt: c.u.assign(n_, 0); break;
    case Kind::kString: c.s.assign(n_, std::string()); break;
  }
  columns_.push_back(std::move(c));
  return columns_.back();
}

py::dict BatchInfoWriter::Finish() const {
  py::dict d;
  const py::ssize_t n = n_;
  for (const Column& c : columns_) {
    py::array_t<bool> mask(n);
    for (py::ssize_t k = 0; k < n; ++k) mask.mutable_data()[k] = c.mask[k];
    py::object values;
    switch (c.kind) {
      case Kind::kFloat: {
        py::array_t<double> a(n);
        std::copy(c.f.begin(), c.f.end(), a.mutable_data());
        values = a;
        break;
      }
      case Kind::kInt: {
        py::array_t<std::int64_t> a(n);
        std::copy(c.i.begin(), c.i.end(), a.mutable_data());
        values = a;
        break;
      }
      case Kind::kBool: {
        py::array_t<bool> a(n);
        for (py::ssize_t k = 0; k < n; ++k) a.mutable_data()[k] = c.i[k] != 0;
        values = a;
        break;
      }
      case Kind::kUInt: {
        py::array_t<std::uint64_t> a(n);
        std::copy(c.u.begin(), c.u.end(), a.mutable_data());
        values = a;
        break;
      }
      case Kind::kString: {
        py::object a = py::module_::import("numpy").attr("full")(n, py::none(), "dtype"_a = "O");
        for (py::ssize_t k = 0; k < n; ++k)
          if (c.mask[k]) a[py::int_(k)] = py::str(c.s[k]);
        values = a;
        break;
      }
    }
    d[py::str(c.name)] = values;
    d[py::str("_" + c.name)] = mask;
  }
  return d;
}

}  // namespace isim::python
