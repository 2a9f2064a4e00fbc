// Toy problems for the generic method, each with an independent expectation.
#pragma once

#include <cmath>

#include "isim/policy/method/problem.hpp"

namespace isim::policy::method::testing {

// Scalar x' = x - sinh(u): D = x (x - sinh u), nonlinear (monotone) in u. With V = x^2/2,
// W = x^2 the exact input is u* = asinh((1 + eta) x) while |(1 + eta) x| <= sinh(u_max).
inline Problem SinhProblem(double eta, double u_max, double x_max) {
  Problem p;
  p.name = "toy_sinh";
  p.state_names = {"x"};
  p.input_names = {"u"};
  p.roi_lo = Eigen::VectorXd::Constant(1, -x_max);
  p.roi_hi = Eigen::VectorXd::Constant(1, x_max);
  p.u_lo = Eigen::VectorXd::Constant(1, -u_max);
  p.u_hi = Eigen::VectorXd::Constant(1, u_max);
  p.eta = eta;
  p.f = [](const Eigen::VectorXd& x, const Eigen::VectorXd& u, Eigen::VectorXd* xd) {
    (*xd)(0) = x(0) - std::sinh(u(0));
  };
  p.V = [](const Eigen::VectorXd& x) { return 0.5 * x(0) * x(0); };
  p.dVdx = [](const Eigen::VectorXd& x, Eigen::VectorXd* g) { (*g)(0) = x(0); };
  p.W = [](const Eigen::VectorXd& x) { return x(0) * x(0); };
  return p;  // no dDdu: the solver differentiates numerically
}

// Scalar x' = x cos(u), u in [0, 2 pi]: D = x^2 cos u, non-monotone; the box centre u = pi is a
// stationary point of D (Gauss-Newton alone cannot leave it). Roots: cos u = -eta.
inline Problem CosProblem(double eta) {
  Problem p;
  p.name = "toy_cos";
  p.state_names = {"x"};
  p.input_names = {"u"};
  p.roi_lo = Eigen::VectorXd::Constant(1, -2);
  p.roi_hi = Eigen::VectorXd::Constant(1, 2);
  p.u_lo = Eigen::VectorXd::Constant(1, 0);
  p.u_hi = Eigen::VectorXd::Constant(1, 2 * M_PI);
  p.eta = eta;
  p.f = [](const Eigen::VectorXd& x, const Eigen::VectorXd& u, Eigen::VectorXd* xd) {
    (*xd)(0) = x(0) * std::cos(u(0));
  };
  p.V = [](const Eigen::VectorXd& x) { return 0.5 * x(0) * x(0); };
  p.dVdx = [](const Eigen::VectorXd& x, Eigen::VectorXd* g) { (*g)(0) = x(0); };
  p.W = [](const Eigen::VectorXd& x) { return x(0) * x(0); };
  return p;
}

// Independent D of the two-input toy below.
inline double TwoInputD(const Eigen::VectorXd& x, const Eigen::VectorXd& u) {
  const double f1 = x(1) + u(0) * u(0) * u(0) - 0.5 * std::sin(u(1));
  const double f2 = -x(0) + u(0) * u(1) - std::tanh(u(1));
  return x(0) * f1 + 2 * x(1) * f2;
}

// Two states, two inputs entering nonlinearly and coupled:
//   x1' = x2 + u1^3 - 0.5 sin(u2),  x2' = -x1 + u1 u2 - tanh(u2),  V = x1^2/2 + x2^2, W = |x|^2.
inline Problem TwoInputProblem(double eta) {
  Problem p;
  p.name = "toy_two_inputs";
  p.state_names = {"x1", "x2"};
  p.input_names = {"u1", "u2"};
  p.roi_lo = Eigen::Vector2d(-1, -1);
  p.roi_hi = Eigen::Vector2d(1, 1);
  p.u_lo = Eigen::Vector2d(-2, -2);
  p.u_hi = Eigen::Vector2d(2, 2);
  p.eta = eta;
  p.f = [](const Eigen::VectorXd& x, const Eigen::VectorXd& u, Eigen::VectorXd* xd) {
    (*xd)(0) = x(1) + u(0) * u(0) * u(0) - 0.5 * std::sin(u(1));
    (*xd)(1) = -x(0) + u(0) * u(1) - std::tanh(u(1));
  };
  p.V = [](const Eigen::VectorXd& x) { return 0.5 * x(0) * x(0) + x(1) * x(1); };
  p.dVdx = [](const Eigen::VectorXd& x, Eigen::VectorXd* g) {
    (*g)(0) = x(0);
    (*g)(1) = 2 * x(1);
  };
  p.W = [](const Eigen::VectorXd& x) { return x.squaredNorm(); };
  return p;
}

}  // namespace isim::policy::method::testing
