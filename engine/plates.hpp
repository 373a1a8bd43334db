#pragma once
// The rough plates that bound the gap: each a layer of grains moving as one
// rigid body ("a collection of particles that move as a rigid object", SI).
// Two kinds:
//   random   a slab cut from a random frictionless packing (as the rough base
//            of Silbert et al. 2001): disordered in x, y and z, so it
//            templates no crystal; the default (docs/plates.md measures why);
//   lattice  a square lattice with jitter: dense enough that no grain fits
//            through a hole, but a template for crystalline layers under
//            shear (kept for comparisons and for old catalogs).
// A frictionless backstop plane behind each plate (in Engine) stops the rare
// grain squeezed through a hole at an impact. Plates of touching spheres are
// too smooth: the top plate decouples and runs away.
#include <cstdint>
#include <string>

#include "engine/box.hpp"
#include "engine/random.hpp"
#include "engine/scene.hpp"

namespace jamfarm {

struct PlateSpec {
  enum class Kind { random, lattice };
  Kind kind = Kind::random;
  // random: the slab's grain centres span `thickness` in z around the plate's
  // mean centre plane, cut from a packing at nominal phi source_phi.
  double thickness = 1.0;     // D
  double source_phi = 0.64;   // frictionless random close packing
  // lattice:
  double spacing = 4.0 / 3.0;  // mean in-plane spacing of the plate grains, D (< sqrt(2))
  double jitter_xy = 0.03;     // each grain displaced uniformly by +-jitter_xy in x and y, D
  double jitter_z = 0.2;       // and by +-jitter_z/2 in z, D
  double diameter = 1.0;       // plate grains' diameter, D (lattice only; random plates have D)
};

const char* to_string(PlateSpec::Kind k);
PlateSpec::Kind plate_kind_from_string(const std::string& s);  // throws on unknown

// A lattice plate whose grains' centres lie around z = z_centre (so its inner
// face is at z_centre +- diameter/2). Throws std::invalid_argument for a spec
// that lets grains fall through or does not tile the box.
Plate make_lattice_plate(const Box& box, double z_centre, const PlateSpec& spec, Random& rng);

// Two random plates, bottom then top, from one periodic frictionless packing
// prepared with the preparation protocol (two slabs of it, far apart), their
// centres spanning `thickness` around z_bottom and z_top.
struct PlatePair {
  Plate bottom, top;
};
PlatePair make_random_plates(const Box& box, double z_bottom, double z_top, const PlateSpec& spec,
                             std::uint64_t seed);

// Both plates of the gap, of the spec's kind: the bottom one's mean inner
// face at z = 0, the top one's at z = lz, each plate grain of mass M.
void add_plates(Scene& scene, const PlateSpec& spec, Random& rng);

}  // namespace jamfarm
