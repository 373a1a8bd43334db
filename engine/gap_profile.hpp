#pragma once
// Profiles across the gap (z): packing fraction and mean streaming velocity
// in slabs, with the plates' velocities at the ends, so that wall slip (a jump
// between the plate and the first layer) and shear banding or layering are
// visible.
#include <vector>

#include "engine/engine.hpp"

namespace jamfarm {

struct GapProfile {
  std::vector<double> z;            // slab centres, D (0 = bottom plate's inner face)
  std::vector<double> packing;      // volume fraction of grain centres' slab, counted by centre
  std::vector<double> velocity_x;   // mean v_x of the grains in the slab, D/tau (0 if empty)
  double bottom_velocity_x = 0;     // the fixed plate
  double top_velocity_x = 0;        // the driven plate
  // Relative slip at the walls: 1 - (v_top_layer - v_bottom_layer) / v_plate,
  // 0 for a profile that spans the whole plate velocity, 1 when the packing
  // does not shear at all (the plate slides over it).
  double wall_slip() const;
};

GapProfile gap_profile(const Engine& engine, int slabs);

}  // namespace jamfarm
