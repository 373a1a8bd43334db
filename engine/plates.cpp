#include "engine/plates.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace jamfarm {

const char* to_string(PlateSpec::Kind k) { return k == PlateSpec::Kind::lattice ? "lattice" : "random"; }

PlateSpec::Kind plate_kind_from_string(const std::string& s) {
  if (s == "random") return PlateSpec::Kind::random;
  if (s == "lattice") return PlateSpec::Kind::lattice;
  throw std::invalid_argument("plates: \"" + s + "\" is not a plate kind (expected random or lattice)");
}

Plate make_lattice_plate(const Box& box, double z_centre, const PlateSpec& spec, Random& rng) {
  if (!(spec.spacing > 0) || spec.spacing + 2 * spec.jitter_xy >= std::sqrt(2.0) * spec.diameter)
    throw std::invalid_argument("plate: spacing + 2 jitter_xy must be below sqrt(2) D, or grains fall through");
  if (spec.jitter_xy < 0 || spec.jitter_z < 0) throw std::invalid_argument("plate: jitter must be >= 0");
  const int nx = std::max(1, static_cast<int>(std::lround(box.lx / spec.spacing)));
  const int ny = std::max(1, static_cast<int>(std::lround(box.ly / spec.spacing)));
  const double ax = box.lx / nx, ay = box.ly / ny;
  Plate p;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const double x = (i + 0.5) * ax + rng.uniform(-spec.jitter_xy, spec.jitter_xy);
      const double y = (j + 0.5) * ay + rng.uniform(-spec.jitter_xy, spec.jitter_xy);
      const double z = z_centre + rng.uniform(-0.5 * spec.jitter_z, 0.5 * spec.jitter_z);
      p.add(box.wrap(Vec3(x, y, z)), spec.diameter, 1.0);
    }
  return p;
}

void add_plates(Scene& scene, const PlateSpec& spec, Random& rng) {
  if (spec.kind == PlateSpec::Kind::lattice) {
    const double r = 0.5 * spec.diameter;
    scene.bottom = make_lattice_plate(scene.box, -r, spec, rng);
    scene.top = make_lattice_plate(scene.box, scene.box.lz + r, spec, rng);
    return;
  }
  // Random plates have grains of diameter D: mean centre planes half a D
  // behind the faces.
  PlatePair p = make_random_plates(scene.box, -0.5, scene.box.lz + 0.5, spec, rng.bits());
  scene.bottom = std::move(p.bottom);
  scene.top = std::move(p.top);
}

}  // namespace jamfarm
