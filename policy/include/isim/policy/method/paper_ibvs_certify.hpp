// The case study's certificate (`interceptsim certify`, certify.hpp): its bounding of D and the
// pipeline that certifies a trained policy file's networks and returns the result files.
//
// Bounding of D for one axis (x; y alike with the y rate):
//   D_x = pbar_x (c_z pbar_x') / c_z, c_z pbar_x' = v_z pbar_x - v_x - c_z (1 + pbar_x^2) omega_y
// (render/image_kinematics.hpp, DepthScaledImageRateX). The depth-scaled rate is evaluated twice
// over the box: on affine forms (the network's CROWN bound of v_x against the states, so that
// v_x cancels against v_z pbar_x) and on intervals (v_x's interval); the intersection of the two,
// multiplied by pbar_x's interval and divided by c_z's (> 0), encloses D. As pbar_x's box never
// holds 0 (it is cut at +-epsilon), D's sign is then the rate's, decided exactly. The split score
// of a state is its coefficient in the affine rate: how much it moves the rate over the box.
#pragma once

#include <vector>

#include "isim/policy/method/certify.hpp"
#include "isim/policy/method/paper_ibvs.hpp"

namespace isim::policy::method {

struct PaperCertifyOptions {
  std::vector<Axis> axes = {Axis::kX, Axis::kY};
  CertifyOptions certify;
  MlpBoundMethod bounds = MlpBoundMethod::kBoth;
};

// The bounding MakePaperIbvsProblem attaches to the axis problem.
DBounding PaperIbvsDBounding(Axis axis);

// The clamps paper_nn applies before the network (PaperNnParams: v_z_mps to [0.1, 15] m/s,
// c_z_m to [0.5, 50] m); none on the other inputs.
void PaperNnClamps(const MlpSpec& net, Eigen::VectorXd* lo, Eigen::VectorXd* hi);

// The certificate of one axis' network of the policy file, as paper_nn flies it.
CertifyResult CertifyPaperAxis(const PolicyFile& file, const PaperIbvsConfig& cfg, Axis axis,
                               const PaperCertifyOptions& opt);

// Both (or the chosen) axes: the certify.json document, boxes.csv and the map CSVs
// (certify_map_<axis>_<n>.csv: the leaves cut by verify's map slices). Throws isim::InputError
// for bad options (the option named) and a policy that does not fit the problem.
MethodOutput CertifyPaperIbvs(const PolicyFile& file, const PaperIbvsConfig& cfg, const PaperCertifyOptions& opt,
                              const LogFn& log = nullptr);

}  // namespace isim::policy::method
