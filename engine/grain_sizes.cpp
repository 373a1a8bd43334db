#include "engine/grain_sizes.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace jamfarm {

const char* to_string(GrainSizes::Kind k) {
  switch (k) {
    case GrainSizes::Kind::mono: return "mono";
    case GrainSizes::Kind::uniform: return "uniform";
    case GrainSizes::Kind::bidisperse: return "bidisperse";
  }
  return "?";
}

GrainSizes::Kind grain_sizes_kind_from_string(const std::string& s) {
  if (s == "mono") return GrainSizes::Kind::mono;
  if (s == "uniform") return GrainSizes::Kind::uniform;
  if (s == "bidisperse") return GrainSizes::Kind::bidisperse;
  throw std::invalid_argument("grain sizes: \"" + s + "\" is not a size distribution (expected mono, uniform or bidisperse)");
}

void GrainSizes::check() const {
  if (kind == Kind::uniform && !(width >= 0 && width < 0.5))
    throw std::invalid_argument("grain sizes: uniform width must be in [0, 0.5) D");
  if (kind == Kind::bidisperse && !(ratio >= 1 && ratio <= 3))
    throw std::invalid_argument("grain sizes: bidisperse ratio must be in [1, 3]");
  if (kind == Kind::bidisperse && !(fraction >= 0 && fraction <= 1))
    throw std::invalid_argument("grain sizes: bidisperse fraction must be in [0, 1]");
}

std::vector<double> GrainSizes::diameters(std::size_t n) const {
  std::vector<double> d(n, 1.0);
  if (n == 0) return d;
  const double count = static_cast<double>(n);
  if (kind == Kind::uniform) {
    // Midpoint quantiles of the uniform distribution: mean exactly 1.
    for (std::size_t k = 0; k < n; ++k)
      d[k] = 1.0 + width * (2.0 * (static_cast<double>(k) + 0.5) / count - 1.0);
  } else if (kind == Kind::bidisperse) {
    const auto large = static_cast<std::size_t>(std::lround(fraction * count));
    // Small diameter s and large ratio * s with number mean 1.
    const double s = 1.0 / (1.0 + (ratio - 1.0) * static_cast<double>(large) / count);
    for (std::size_t k = 0; k < n; ++k) d[k] = k < n - large ? s : ratio * s;
  }
  return d;
}

double GrainSizes::volume(std::size_t n) const {
  if (kind == Kind::mono) return static_cast<double>(n) * std::numbers::pi / 6.0;
  double v = 0;
  for (double x : diameters(n)) v += std::numbers::pi / 6.0 * x * x * x;
  return v;
}

}  // namespace jamfarm
