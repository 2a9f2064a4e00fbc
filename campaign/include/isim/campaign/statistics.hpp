// Campaign statistics: quantiles and the Wilson score interval of a success rate.
#pragma once

#include <vector>

namespace isim::campaign {

// The q-quantile (0 <= q <= 1) of `v` with linear interpolation between order statistics
// (numpy's default); NaN for an empty vector.
double Quantile(std::vector<double> v, double q);

// 95 % Wilson score interval for k successes in n trials ([0, 1] when n = 0).
void WilsonInterval(int k, int n, double* lo, double* hi);

}  // namespace isim::campaign
