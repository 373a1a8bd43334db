#pragma once
// The rigid plates as the engine moves them: their grains' positions at zero
// displacement, the masses their contacts see, and the top plate's
// displacement, velocity, load and applied stress. Saved and loaded by its
// own field list.
#include <vector>

#include "engine/vec.hpp"

namespace jamfarm {

struct PlateState {
  std::vector<Vec3> bottom_ref, top_ref;  // plate grains at zero displacement
  std::vector<double> top_grain_mass, bottom_mass;
  double mass = 0;                // the top plate's
  Vec2 x = Vec2::Zero(), v = Vec2::Zero();  // the top plate's displacement and velocity in x, y
  Vec3 force = Vec3::Zero();      // force of the grains on the top plate
  bool top_frozen = false;
  Vec2 sigma = Vec2::Zero();      // applied shear stress, kn/D

  // One list for both directions (io: BinaryWriter or BinaryReader), in the
  // order of the checkpoint format.
  template <class IO, class Self>
  static void fields(IO& io, Self& self) {
    for (auto* a : {&self.bottom_ref, &self.top_ref}) io.vec(*a);
    for (auto* a : {&self.top_grain_mass, &self.bottom_mass}) io.vec(*a);
    io.pod(self.mass);
    io.pod(self.x);
    io.pod(self.v);
    io.pod(self.force);
    io.pod(self.top_frozen);
    io.pod(self.sigma);
  }
};

}  // namespace jamfarm
