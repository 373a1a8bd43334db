#pragma once
// Every particle's state as arrays, one entry per particle: grains 0..n-1,
// then the bottom plate's grains, then the top plate's. The Engine's largest
// part, saved and loaded by its own field list.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "engine/vec.hpp"

namespace jamfarm {

struct ParticleArrays {
  std::size_t n = 0, nb = 0, nt = 0;  // grains, bottom-plate and top-plate grains
  std::size_t first_top = 0;          // index of the first top-plate grain
  std::vector<Vec3> x, v, omega, f, torque;
  std::vector<double> radius, inv_contact_mass;
  // Grains only.
  std::vector<double> mass, inv_mass, inv_inertia;
  // Grains sit in memory in spatial order: slot -> scene index and back.
  std::vector<std::uint32_t> id, slot, identity;

  // One list for both directions (io: BinaryWriter or BinaryReader), in the
  // order of the checkpoint format.
  template <class IO, class Self>
  static void fields(IO& io, Self& self) {
    io.pod(self.n);
    io.pod(self.nb);
    io.pod(self.nt);
    io.pod(self.first_top);
    for (auto* a : {&self.x, &self.v, &self.omega, &self.f, &self.torque}) io.vec(*a);
    for (auto* a : {&self.radius, &self.inv_contact_mass, &self.mass, &self.inv_mass, &self.inv_inertia}) io.vec(*a);
    for (auto* a : {&self.id, &self.slot, &self.identity}) io.vec(*a);
  }
};

}  // namespace jamfarm
