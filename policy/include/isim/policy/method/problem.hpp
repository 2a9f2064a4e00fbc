// A control problem in the form the paper's method needs (section POLICY GENERATE):
//   x' = f(x, u),  Lyapunov candidate V(x),  D(x, u) = dV/dx(x) . f(x, u)  (Eq. abstratdfunction),
//   a positive-definite W(x) and eta > 0 for the dataset condition (Eq. searchingdatacondition),
//   a region of interest (a box per state) and bounds on the input (a box per input).
// Nothing here is specific to the interception case study (see paper_ibvs.hpp for that).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "isim/policy/method/d_bounding.hpp"

namespace isim::policy::method {

struct Problem {
  std::string name;
  std::vector<std::string> state_names;  // one per state, with units ("c_z_m", "pbar_x")
  std::vector<std::string> input_names;  // one per input ("v_x_mps")
  Eigen::VectorXd roi_lo, roi_hi;        // region of interest, per state (lo < hi)
  Eigen::VectorXd u_lo, u_hi;            // input bounds, per input (lo < hi)
  double eta = 1.0;                      // > 0
  // Indices of the states the policy observes, in the order the network takes them.
  // Empty: all states, in order.
  std::vector<int> policy_inputs;

  // Dynamics: writes x' (state_dim) for state x and input u.
  std::function<void(const Eigen::VectorXd& x, const Eigen::VectorXd& u, Eigen::VectorXd* xdot)> f;
  std::function<double(const Eigen::VectorXd& x)> V;
  // Gradient of V: writes dV/dx (state_dim).
  std::function<void(const Eigen::VectorXd& x, Eigen::VectorXd* dVdx)> dVdx;
  // W(0) = 0, W(x) > 0 wherever V(x) > 0.
  std::function<double(const Eigen::VectorXd& x)> W;
  // Optional: gradient of D with respect to u (input_dim). Finite differences when unset.
  std::function<void(const Eigen::VectorXd& x, const Eigen::VectorXd& u, Eigen::VectorXd* dDdu)>
      dDdu;
  // Optional: bounds of D over boxes of states, for certification (certify.hpp). A problem
  // without `certify.bound` cannot be certified (Certify refuses it).
  DBounding certify;

  int state_dim() const { return static_cast<int>(state_names.size()); }
  int input_dim() const { return static_cast<int>(input_names.size()); }
  // policy_inputs with the default (all states) filled in.
  std::vector<int> PolicyInputs() const;
  // Names of the policy's inputs (subset of state_names).
  std::vector<std::string> PolicyInputNames() const;
};

// Scratch space for D evaluations (one per thread).
struct ProblemWorkspace {
  Eigen::VectorXd xdot, grad;
};

// D(x, u) = dV/dx(x) . f(x, u).
double EvalD(const Problem& p, const Eigen::VectorXd& x, const Eigen::VectorXd& u,
             ProblemWorkspace* ws);

// Checks a problem: sizes, non-empty RoI and input box, eta > 0, and probes W and V on a
// deterministic set of RoI points (W finite and >= 0, W > 0 wherever V > 0). Throws
// isim::InputError with a message naming the offending part ("key" prefix is prepended, e.g. the
// config key the problem was built from). A dV/dx that disagrees with finite differences of V is
// a bug in the problem's code: isim::InvariantError.
void ValidateProblem(const Problem& p, const std::string& key = "problem");

}  // namespace isim::policy::method
