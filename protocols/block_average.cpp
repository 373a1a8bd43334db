#include "protocols/block_average.hpp"

#include <algorithm>
#include <cmath>

namespace jamfarm {

BlockAverage block_average(const std::vector<double>& samples) {
  BlockAverage r;
  const std::size_t n = samples.size();
  if (n == 0) return r;
  double sum = 0;
  for (double s : samples) sum += s;
  r.mean = sum / static_cast<double>(n);
  std::vector<double> level = samples;
  int levels = 0;
  while (level.size() >= 8) {
    double var = 0;
    for (double s : level) var += (s - r.mean) * (s - r.mean);
    const double m = static_cast<double>(level.size());
    const double err = std::sqrt(var / (m * (m - 1)));
    if (err >= r.error) {
      r.error = err;
      r.blocks = static_cast<int>(level.size());
    }
    ++levels;
    std::vector<double> next(level.size() / 2);
    for (std::size_t k = 0; k < next.size(); ++k) next[k] = 0.5 * (level[2 * k] + level[2 * k + 1]);
    level.swap(next);
  }
  r.reliable = n >= 16 && levels >= 2;
  return r;
}

BlockAverage mean_velocity(const std::vector<double>& x, double dt) {
  std::vector<double> v;
  for (std::size_t k = 1; k < x.size(); ++k) v.push_back((x[k] - x[k - 1]) / dt);
  BlockAverage r = block_average(v);
  // The mean of the block velocities is exactly the net displacement over the time.
  if (x.size() >= 2) r.mean = (x.back() - x.front()) / (dt * static_cast<double>(x.size() - 1));
  return r;
}

}  // namespace jamfarm
