#pragma once
// What a run watches, cheap to read at any step (Engine::observables()).
#include <cstddef>
#include <cstdint>

#include "engine/vec.hpp"

namespace jamfarm {

struct Observables {
  double time = 0;  // tau
  std::int64_t step = 0;
  Vec2 plate_displacement = Vec2::Zero();  // top plate travel since the scene began, D
  Vec2 plate_velocity = Vec2::Zero();      // D/tau
  // Energies of the mobile grains, M D^2/tau^2.
  double kinetic_translational = 0;  // K_t = sum 1/2 M v^2
  double kinetic_rotational = 0;     // K_r = sum 1/2 I omega^2, I = M D^2/10
  double elastic_normal = 0;         // U_n = sum over contacts 1/2 kn delta^2
  double elastic_tangential = 0;     // U_t = sum over contacts 1/2 kt |u_t|^2
  // Mean contact number per mobile grain: Z = (2 C_gg + C_gp) / N, with C_gg the
  // grain-grain and C_gp the grain-plate contacts (overlap > 0) at this step.
  double contact_number = 0;
  std::size_t contacts = 0;        // C_gg + C_gp
  double sliding_fraction = 0;     // contacts at the Coulomb cap / contacts (0 if none)
  // Normal pressure on the top plate: the z force the grains exert on it divided
  // by lx ly, in units of kn/D like sigma (positive pushes the plate outwards).
  // In a box periodic in z (no plates): the normal contact forces' virial
  // pressure (1/3V) sum kn delta |r_ij|, so a bulk packing can be told jammed.
  double pressure = 0;
  double max_overlap = 0;  // largest overlap at the last force evaluation, D
};

}  // namespace jamfarm
