// Random rough plates: two slabs of one periodic frictionless packing
// (plates.hpp). The packing is prepared with the preparation protocol itself,
// so the plates are as disordered as the packings they bound.
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "engine/plates.hpp"
#include "engine/preparation.hpp"

namespace jamfarm {

PlatePair make_random_plates(const Box& box, double z_bottom, double z_top, const PlateSpec& spec,
                             std::uint64_t seed) {
  if (!(spec.thickness >= 0.25 && spec.thickness <= 3))
    throw std::invalid_argument("plates: random plate thickness must be in [0.25, 3] D");
  if (!(spec.source_phi >= 0.5 && spec.source_phi <= 0.66))
    throw std::invalid_argument("plates: random plate source_phi must be in [0.5, 0.66]");
  // Two slabs of the source box, 2 D of packing between them and around: the
  // plates' grains share no neighbours. (The box holds >= 3 neighbour cells.)
  const double t = spec.thickness;
  Box source{box.lx, box.ly, 2 * (t + 2), true};
  PreparationSpec prep;
  prep.plates.kind = PlateSpec::Kind::lattice;  // unused: a bulk box has no plates
  // Only the positions matter, not a packing at rest: relaxed once the
  // inflation's overlaps are gone (K_t per grain below 1e-3 M D^2/tau^2).
  prep.kinetic_threshold = 1e-3;
  prep.inflation_time = 0.5;  // tau: a quick quench is as random, at a quarter of the cost
  const std::size_t n = grains_for_phi(source, spec.source_phi);
  ModelParams frictionless = paper_model(0.0);
  const Scene packing = prepare_packing(source, n, frictionless, prep, seed).scene;
  PlatePair out;
  const double half = 0.5 * source.lz;
  for (const Vec3& x : packing.grains.x) {
    const double z = x.z();  // wrapped into [0, lz)
    if (z < t)
      out.bottom.add(Vec3(x.x(), x.y(), z_bottom + (z - 0.5 * t)), 1.0, 1.0);
    else if (z >= half && z < half + t)
      out.top.add(Vec3(x.x(), x.y(), z_top + (z - half - 0.5 * t)), 1.0, 1.0);
  }
  if (out.bottom.size() == 0 || out.top.size() == 0) {
    std::ostringstream os;
    os << "plates: a random plate of thickness " << t << " D in a " << box.lx << " x " << box.ly << " box is empty";
    throw std::invalid_argument(os.str());
  }
  return out;
}

}  // namespace jamfarm
