// Internal to the network bounds (mlp_bounds.cpp): TanhRelaxation with tanh at the ends already
// computed, as the bounds have them.
#pragma once

#include "isim/policy/method/mlp_bounds.hpp"

namespace isim::policy::method {

// tanh_lo, tanh_hi: std::tanh(lo), std::tanh(hi) exactly as libm returns them (they are used as
// libm values, widened by its error bound). lo, hi finite, lo < hi.
TanhLines TanhRelaxationAt(double lo, double hi, double tanh_lo, double tanh_hi);

}  // namespace isim::policy::method
