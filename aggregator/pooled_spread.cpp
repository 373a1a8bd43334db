#include "aggregator/pooled_spread.hpp"

#include <algorithm>
#include <cmath>

namespace jamfarm {

std::vector<double> pooled_errors(const std::vector<Estimate>& means, int neighbours) {
  const int n = static_cast<int>(means.size());
  std::vector<double> out(means.size());
  for (int i = 0; i < n; ++i) {
    const Estimate& m = means[static_cast<std::size_t>(i)];
    double variance = 0, dof = 0;  // of (x - mean) / mean between seeds
    for (int j = std::max(0, i - neighbours); j <= std::min(n - 1, i + neighbours); ++j) {
      const Estimate& e = means[static_cast<std::size_t>(j)];
      if (e.n < 2 || e.value == 0) continue;
      const double relative_std = e.error * std::sqrt(static_cast<double>(e.n)) / std::abs(e.value);
      variance += (e.n - 1) * relative_std * relative_std;
      dof += e.n - 1;
    }
    out[static_cast<std::size_t>(i)] =
        dof > 0 ? std::abs(m.value) * std::sqrt(variance / dof) / std::sqrt(static_cast<double>(std::max(m.n, 1)))
                : m.error;
  }
  return out;
}

FitData fit_data(const std::vector<double>& phi, const std::vector<Estimate>& means) {
  FitData d;
  d.phi = phi;
  const std::vector<double> err = pooled_errors(means);
  for (std::size_t i = 0; i < means.size(); ++i) {
    d.y.push_back(means[i].value);
    d.err.push_back(std::max(err[i], 1e-3 * std::abs(means[i].value)));
  }
  return d;
}

}  // namespace jamfarm
