#pragma once
// The simulation box: periodic in x and y, bounded in z by the plates (or, for
// scenes without plates, optionally periodic in z too).
#include <cmath>

#include "engine/vec.hpp"

namespace jamfarm {

struct Box {
  double lx = 16, ly = 16, lz = 8;  // D; lz is the gap between the plates' inner planes
  bool periodic_z = false;          // only for plate-less test scenes

  double area() const { return lx * ly; }
  double volume() const { return lx * ly * lz; }
  // Wrap a position into [0, l) along the periodic directions.
  Vec3 wrap(Vec3 x) const {
    x.x() -= lx * std::floor(x.x() / lx);
    x.y() -= ly * std::floor(x.y() / ly);
    if (periodic_z) x.z() -= lz * std::floor(x.z() / lz);
    return x;
  }
  // Nearest periodic image of a separation vector.
  Vec3 nearest_image(Vec3 d) const {
    d.x() -= lx * std::nearbyint(d.x() / lx);
    d.y() -= ly * std::nearbyint(d.y() / ly);
    if (periodic_z) d.z() -= lz * std::nearbyint(d.z() / lz);
    return d;
  }
};

}  // namespace jamfarm
