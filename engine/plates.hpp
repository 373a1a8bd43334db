#pragma once
// The rough plates that bound the gap: each a layer of grains with disorder in
// position, dense enough that no grain fits through a hole without overlapping
// (a frictionless backstop plane behind each plate, in Engine, stops the rare
// grain squeezed through at an impact), and rough enough that the packing
// shears instead of slipping at the wall: plates of touching spheres are
// too smooth and the top plate decouples and runs away.
#include "engine/box.hpp"
#include "engine/random.hpp"
#include "engine/scene.hpp"

namespace jamfarm {

struct PlateSpec {
  double spacing = 4.0 / 3.0;  // mean in-plane spacing of the plate grains, D (< sqrt(2))
  double jitter_xy = 0.03;     // each grain displaced uniformly by +-jitter_xy in x and y, D
  double jitter_z = 0.2;       // and by +-jitter_z/2 in z, D
  double diameter = 1.0;       // plate grains' diameter, D
};

// A plate whose grains' centres lie around z = z_centre (so its inner face is
// at z_centre +- diameter/2). Throws std::invalid_argument for a spec that lets
// grains fall through or does not tile the box.
Plate make_plate(const Box& box, double z_centre, const PlateSpec& spec, Random& rng);

// Both plates of the gap: the bottom one's inner face at z = 0, the top one's
// at z = lz (on average), each plate grain of mass M.
void add_plates(Scene& scene, const PlateSpec& spec, Random& rng);

}  // namespace jamfarm
