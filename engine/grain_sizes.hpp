#pragma once
// The grains' diameters: monodisperse (the paper), or an optional size
// dispersity that frustrates the shear-induced ordering of identical spheres.
// D, the unit of length, is the number-mean diameter; a grain's mass follows
// its volume (M at diameter D) and its moment of inertia m d^2 / 10.
//
// The diameters of N grains are deterministic quantiles of the distribution,
// not random draws: the total grain volume, hence phi, is then a function of
// N alone, and the phi calibration's bisection over N stays exact. Which
// grain gets which diameter is the preparation's (seeded) choice.
#include <cstddef>
#include <string>
#include <vector>

namespace jamfarm {

struct GrainSizes {
  enum class Kind { mono, uniform, bidisperse };
  Kind kind = Kind::mono;
  double width = 0.0;     // uniform: diameters evenly spread over [1 - width, 1 + width] D
  double ratio = 1.4;     // bidisperse: large / small diameter
  double fraction = 0.5;  // bidisperse: number fraction of large grains

  bool monodisperse() const { return kind == Kind::mono; }
  // The N diameters, D, ascending, number mean 1 D.
  std::vector<double> diameters(std::size_t n) const;
  // Their total volume, sum of pi d^3 / 6, D^3.
  double volume(std::size_t n) const;
  // Throws std::invalid_argument naming the bad parameter.
  void check() const;
};

const char* to_string(GrainSizes::Kind k);
GrainSizes::Kind grain_sizes_kind_from_string(const std::string& s);  // throws on unknown

}  // namespace jamfarm
