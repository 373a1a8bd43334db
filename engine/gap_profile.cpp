#include "engine/gap_profile.hpp"

#include <cmath>
#include <numbers>

namespace jamfarm {

GapProfile gap_profile(const Engine& e, int slabs) {
  GapProfile p;
  const Box& box = e.box();
  const double h = box.lz / slabs;
  p.z.resize(slabs);
  p.packing.assign(slabs, 0.0);
  p.velocity_x.assign(slabs, 0.0);
  std::vector<int> count(slabs, 0);
  for (int s = 0; s < slabs; ++s) p.z[s] = (s + 0.5) * h;
  const Scene sc = e.scene();
  for (std::size_t i = 0; i < sc.grains.size(); ++i) {
    const int s = static_cast<int>(std::floor(sc.grains.x[i].z() / h));
    if (s < 0 || s >= slabs) continue;
    const double d = sc.grains.diameter[i];
    p.packing[s] += std::numbers::pi / 6.0 * d * d * d;
    p.velocity_x[s] += sc.grains.v[i].x();
    ++count[s];
  }
  for (int s = 0; s < slabs; ++s) {
    p.packing[s] /= box.area() * h;
    if (count[s]) p.velocity_x[s] /= count[s];
  }
  p.top_velocity_x = e.plate_velocity().x();
  return p;
}

double GapProfile::wall_slip() const {
  if (velocity_x.empty() || top_velocity_x == bottom_velocity_x) return 0.0;
  return 1.0 - (velocity_x.back() - velocity_x.front()) / (top_velocity_x - bottom_velocity_x);
}

}  // namespace jamfarm
