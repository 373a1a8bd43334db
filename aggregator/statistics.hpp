#pragma once
// Sample mean and standard deviation, shared by the point summaries (standard
// errors between seeds) and the bootstrap (spread of the replicas).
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

}  // namespace jamfarm
