#pragma once
// The velocity-Verlet kicks and drift of the grains, as loops over raw
// arrays: the per-particle scalar (half dt / m) is formed first and then
// multiplies each component, exactly as the Eigen expressions
// v += (half * inv_mass) * f did, so the trajectory is the same to the bit.
// Why not Eigen's Vec3 loops: the vectors' data pointers were reloaded at
// every particle (stores through them may alias the vector objects), and
// the running maxima formed one serial chain of maxsd; here the pointers are
// locals and the maxima four independent chains (a maximum is exact in any
// order; a NaN is skipped either way and caught by the blow-up check).
#include <algorithm>
#include <cstddef>

#include "engine/max_chains.hpp"
#include "engine/vec.hpp"

namespace jamfarm {

static_assert(sizeof(Vec3) == 3 * sizeof(double), "the kicks read Vec3 arrays as packed triples of doubles");

struct DriftMaxima {
  double since_build = 0, since_prune = 0;  // squared displacements
};

namespace integration_detail {

inline double squared_distance(const double* a, const double* b) {
  const double dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
  return (dx * dx + dy * dy) + dz * dz;  // as Eigen's squaredNorm sums it
}

// max over i < n of |x_i - x0_i|^2.
inline double max_squared_displacement(const double* x, const double* x0, std::size_t n) {
  return max_over(n, [&](std::size_t i) { return squared_distance(x + 3 * i, x0 + 3 * i); });
}

}  // namespace integration_detail

// v_i += (half inv_mass_i) f_i for i < n (velocities or spins); returns
// max |v_i|^2 after the kick when `speed` is asked for, else 0.
inline double half_kick(Vec3* v_vec, const Vec3* f_vec, const double* inv_mass, double half, std::size_t n,
                        bool speed = false) {
  double* const v = reinterpret_cast<double*>(v_vec);
  const double* const f = reinterpret_cast<const double*>(f_vec);
  for (std::size_t i = 0; i < n; ++i) {
    const double s = half * inv_mass[i];
    for (int d = 0; d < 3; ++d) v[3 * i + d] += s * f[3 * i + d];
  }
  if (!speed) return 0;
  return max_over(n, [&](std::size_t k) {
    const double* a = v + 3 * k;
    return (a[0] * a[0] + a[1] * a[1]) + a[2] * a[2];
  });
}

// The first half of a step for grains 0..n-1: kick to t + dt/2, drift to
// t + dt; the largest squared displacement since the list's build and since
// its prune (at_prune null: no pruned list).
inline DriftMaxima kick_and_drift(Vec3* x_vec, Vec3* v_vec, const Vec3* f_vec, const double* inv_mass, double half,
                                  double dt, std::size_t n, const Vec3* at_build, const Vec3* at_prune) {
  half_kick(v_vec, f_vec, inv_mass, half, n);
  double* const x = reinterpret_cast<double*>(x_vec);
  const double* const v = reinterpret_cast<const double*>(v_vec);
  for (std::size_t k = 0; k < 3 * n; ++k) x[k] += dt * v[k];
  DriftMaxima out;
  out.since_build = integration_detail::max_squared_displacement(x, reinterpret_cast<const double*>(at_build), n);
  if (at_prune) out.since_prune = integration_detail::max_squared_displacement(x, reinterpret_cast<const double*>(at_prune), n);
  return out;
}

}  // namespace jamfarm
