// interceptsim.LyapunovProblem: the method's axis problem (policy/method/problem.hpp) of a policy
// file, for Python code that needs the dataset condition D(x, u) + eta W(x) <= 0 per state, e.g.
// the constrained RL fine-tuning (learning/rl/isim_rl/lyapunov_constraint.py). D comes from the
// problem's own f and V (through the one image-kinematics module), not from a second copy of its
// formula; for a problem affine in u it is handed over as D(x, u) = a(x) + b(x) . u, so that the
// caller can differentiate it through its own network.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <memory>
#include <string>

#include "isim/base/errors.hpp"
#include "isim/policy/method/paper_ibvs.hpp"
#include "isim/policy/method/policy_file.hpp"
#include "isim/policy/method/problem.hpp"
#include "lyapunov_problem.hpp"

namespace isim::python {
namespace py = pybind11;
using policy::method::Problem;
using Rows = py::array_t<double, py::array::c_style | py::array::forcecast>;

namespace {

struct LyapunovProblem {
  std::string source;
  Problem problem;
};

Eigen::Index RowsOf(const Rows& x, int cols, const char* what) {
  if (x.ndim() != 2 || x.shape(1) != cols)
    throw InputError(std::string(what) + " must have shape (N, " + std::to_string(cols) + ")");
  return static_cast<Eigen::Index>(x.shape(0));
}

// (a, b, W): D(x, u) = a + b . u for every row x (one input: b is (N,)). The problem must be
// affine in u: checked at the input box's ends, else InputError.
py::tuple Terms(const LyapunovProblem& lp, const Rows& states) {
  const Problem& p = lp.problem;
  const int n = p.state_dim();
  if (p.input_dim() != 1) throw InputError(lp.source + ": terms() needs a problem with one input");
  const Eigen::Index rows = RowsOf(states, n, "states");
  py::array_t<double> a(rows), b(rows), w(rows);
  auto in = states.unchecked<2>();
  auto A = a.mutable_unchecked<1>(), B = b.mutable_unchecked<1>(), Wv = w.mutable_unchecked<1>();
  policy::method::ProblemWorkspace ws;
  Eigen::VectorXd x(n), u0 = Eigen::VectorXd::Zero(1), g(1), lo = p.u_lo, hi = p.u_hi;
  {
    py::gil_scoped_release release;
    for (Eigen::Index i = 0; i < rows; ++i) {
      for (int k = 0; k < n; ++k) x(k) = in(i, k);
      const double d0 = policy::method::EvalD(p, x, u0, &ws);
      double slope;
      if (p.dDdu) {
        p.dDdu(x, u0, &g);
        slope = g(0);
      } else {
        slope = policy::method::EvalD(p, x, hi, &ws) - policy::method::EvalD(p, x, lo, &ws);
        slope /= hi(0) - lo(0);
      }
      // Affine in u: D at the input bounds must be a + b u there.
      const double dl = policy::method::EvalD(p, x, lo, &ws), dh = policy::method::EvalD(p, x, hi, &ws);
      const double scale = std::abs(d0) + std::abs(slope) * (std::abs(lo(0)) + std::abs(hi(0))) + 1e-300;
      if (!(std::abs(d0 + slope * lo(0) - dl) <= 1e-9 * scale && std::abs(d0 + slope * hi(0) - dh) <= 1e-9 * scale))
        throw InputError(lp.source + ": problem '" + p.name + "' is not affine in its input at a state of the "
                         "given rows; terms() needs D(x, u) = a(x) + b(x) u");
      A(i) = d0;
      B(i) = slope;
      Wv(i) = p.W(x);
    }
  }
  return py::make_tuple(a, b, w);
}

py::array_t<double> EvalDRows(const LyapunovProblem& lp, const Rows& states, const Rows& inputs) {
  const Problem& p = lp.problem;
  const Eigen::Index rows = RowsOf(states, p.state_dim(), "states");
  if (RowsOf(inputs, p.input_dim(), "inputs") != rows) throw InputError("states and inputs must have the same rows");
  py::array_t<double> out(rows);
  auto s = states.unchecked<2>(), u = inputs.unchecked<2>();
  auto o = out.mutable_unchecked<1>();
  policy::method::ProblemWorkspace ws;
  Eigen::VectorXd x(p.state_dim()), v(p.input_dim());
  for (Eigen::Index i = 0; i < rows; ++i) {
    for (int k = 0; k < p.state_dim(); ++k) x(k) = s(i, k);
    for (int k = 0; k < p.input_dim(); ++k) v(k) = u(i, k);
    o(i) = policy::method::EvalD(p, x, v, &ws);
  }
  return out;
}

py::array_t<double> ToArray(const Eigen::VectorXd& v) {
  py::array_t<double> a(v.size());
  for (Eigen::Index i = 0; i < v.size(); ++i) a.mutable_at(i) = v(i);
  return a;
}

}  // namespace

void BindLyapunovProblem(py::module_& m) {
  py::class_<LyapunovProblem, std::shared_ptr<LyapunovProblem>>(m, "LyapunovProblem",
      "The method's axis problem of a policy file (x' = f(x, u), V, W, eta, the RoI): "
      "D(x, u) = dV/dx . f(x, u) from the problem's own model")
      .def(py::init([](const policy::method::PolicyFile& f, const std::string& axis) {
             if (axis != "x" && axis != "y")
               throw InputError("axis must be 'x' or 'y', got '" + axis + "'");
             const auto cfg = policy::method::ConfigFromPolicy(f);
             auto lp = std::make_shared<LyapunovProblem>();
             lp->source = f.source;
             lp->problem = policy::method::MakePaperIbvsProblem(
                 cfg.problem, axis == "x" ? policy::method::Axis::kX : policy::method::Axis::kY);
             return lp;
           }),
           py::arg("policy_file"), py::arg("axis"))
      .def_property_readonly("name", [](const LyapunovProblem& l) { return l.problem.name; })
      .def_property_readonly("state_names", [](const LyapunovProblem& l) { return l.problem.state_names; })
      .def_property_readonly("input_names", [](const LyapunovProblem& l) { return l.problem.input_names; })
      .def_property_readonly("policy_inputs", [](const LyapunovProblem& l) { return l.problem.PolicyInputs(); },
                             "indices of the states the network takes, in its input order")
      .def_property_readonly("roi_lo", [](const LyapunovProblem& l) { return ToArray(l.problem.roi_lo); })
      .def_property_readonly("roi_hi", [](const LyapunovProblem& l) { return ToArray(l.problem.roi_hi); })
      .def_property_readonly("u_lo", [](const LyapunovProblem& l) { return ToArray(l.problem.u_lo); })
      .def_property_readonly("u_hi", [](const LyapunovProblem& l) { return ToArray(l.problem.u_hi); })
      .def_property_readonly("eta", [](const LyapunovProblem& l) { return l.problem.eta; })
      .def_property_readonly(
          "equilibrium_states", [](const LyapunovProblem& l) { return l.problem.certify.equilibrium_states; },
          "the states that are 0 at the equilibrium (certify's excluded set |x_i| < epsilon)")
      .def("terms", &Terms, py::arg("states"),
           "(a, b, W) per row of states (N, state_dim): D(x, u) = a + b u and the W of the dataset "
           "condition D + eta W <= 0; refuses a problem that is not affine in u")
      .def("d", &EvalDRows, py::arg("states"), py::arg("inputs"), "D(x, u) per row (the problem's f and V)");
}

}  // namespace isim::python
