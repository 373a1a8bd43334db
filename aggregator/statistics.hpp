#pragma once
// Sample mean and standard deviation, shared by the point summaries (standard
// errors between seeds) and the bootstrap (spread of the replicas).
#include <algorithm>
#include <cmath>
#include <vector>

namespace jamfarm {

struct MeanStd {
  double mean = 0, std = 0;  // std: the n - 1 sample deviation (0 for one value)
};

inline MeanStd mean_std(const std::vector<double>& v) {
  MeanStd r;
  if (v.empty()) return r;
  for (double x : v) r.mean += x;
  r.mean /= static_cast<double>(v.size());
  if (v.size() < 2) return r;
  double s = 0;
  for (double x : v) s += (x - r.mean) * (x - r.mean);
  r.std = std::sqrt(s / static_cast<double>(v.size() - 1));
  return r;
}

// The 95% point of Fisher's F with 2 and d degrees of freedom (closed form:
// P(F > x) = (1 + 2x/d)^(-d/2)): whether two more parameters fit
// significantly better.
inline double f_critical_2(double d) { return 0.5 * d * (std::pow(0.05, -2.0 / d) - 1.0); }

// P(chi^2 of one degree of freedom > x): the p-value of a likelihood ratio
// (a deviance lost) where one parameter is held (Wilks).
inline double p_chi2_one_dof(double x) { return std::erfc(std::sqrt(std::max(0.0, x) / 2)); }

}  // namespace jamfarm
