// The interceptsim.LyapunovProblem binding (lyapunov_problem.cpp).
#pragma once

#include <pybind11/pybind11.h>

namespace isim::python {

void BindLyapunovProblem(pybind11::module_& m);

}  // namespace isim::python
