#include "protocols/phi_calibration.hpp"

#include <algorithm>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace jamfarm {

Calibration calibrate_phi(const Box& box, const ModelParams& model, const PreparationSpec& prep,
                          const CalibrationSpec& spec, const EngineOptions& options) {
  if (spec.seeds.empty()) throw std::invalid_argument("phi calibration: no seeds");
  ModelParams frictionless = model;
  frictionless.mu = 0;  // sigma = 0 and the frictionless protocol: the seeds' mu plays no role
  PreparationSpec p = prep;
  p.variant = PreparationSpec::Variant::no_friction;
  Calibration c;
  c.phi_rcp = spec.phi_rcp;
  auto jammed = [&](std::size_t n) {
    CalibrationProbe probe{n, false, 0.0};
    for (auto seed : spec.seeds) {
      try {
        const PreparedPacking pk = prepare_packing(box, n, frictionless, p, seed, options);
        probe.max_pressure = std::max(probe.max_pressure, pk.pressure);
        if (pk.pressure > spec.pressure_threshold) probe.jammed = true;
      } catch (const std::invalid_argument&) {
        probe.jammed = true;  // the grains do not fit: far above jamming
      }
      if (probe.jammed) break;
    }
    c.probes.push_back(probe);
    return probe.jammed;
  };
  std::size_t lo = grains_for_phi(box, spec.phi_low), hi = grains_for_phi(box, spec.phi_high);
  if (jammed(lo) || !jammed(hi)) {
    std::ostringstream os;
    os << "phi calibration: jamming of the frictionless protocol is not bracketed by nominal phi " << spec.phi_low
       << " (N = " << lo << ") and " << spec.phi_high << " (N = " << hi << ")";
    throw std::runtime_error(os.str());
  }
  while (hi - lo > 1) {
    const std::size_t mid = lo + (hi - lo) / 2;
    (jammed(mid) ? hi : lo) = mid;
  }
  c.n_max = lo;
  const double v0 = std::numbers::pi / 6.0;
  c.phi_nominal_max = static_cast<double>(lo) * v0 / box.volume();
  c.dV = box.volume() - static_cast<double>(lo) * v0 / spec.phi_rcp;
  return c;
}

}  // namespace jamfarm
