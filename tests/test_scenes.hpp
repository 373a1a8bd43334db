#pragma once
// Small scenes for the tests.
#include "engine/plates.hpp"
#include "engine/preparation.hpp"
#include "engine/random.hpp"
#include "engine/scene.hpp"

namespace jamfarm::testing {

// The preparation with the lattice plates the physics of the older tests was
// calibrated for (nominal phi, dV of the lattice): what they assert holds there.
inline PreparationSpec lattice_plates() {
  PreparationSpec p;
  p.plates.kind = PlateSpec::Kind::lattice;
  return p;
}

// A plate-less box, periodic in x, y and z.
inline Scene periodic_box(double l, const ModelParams& model) {
  Scene s;
  s.box = Box{l, l, l, true};
  s.model = model;
  return s;
}

// n grains at random, no two touching, with random velocities of scale v.
inline Scene random_gas(std::size_t n, double l, double v, const ModelParams& model, std::uint64_t seed) {
  Scene s = periodic_box(l, model);
  Random rng(seed);
  while (s.grains.size() < n) {
    const Vec3 p(rng.uniform(0, l), rng.uniform(0, l), rng.uniform(0, l));
    bool free = true;
    for (const auto& q : s.grains.x)
      if (s.box.nearest_image(p - q).squaredNorm() < 1.05 * 1.05) free = false;
    if (!free) continue;
    s.grains.add(p);
    s.grains.v.back() = Vec3(rng.uniform(-v, v), rng.uniform(-v, v), rng.uniform(-v, v));
  }
  return s;
}

}  // namespace jamfarm::testing
