#include "protocols/phi_calibration.hpp"

#include <algorithm>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <vector>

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
  // The seeds of one probe are prepared in parallel (OpenMP threads); the
  // probe is then read as the serial search would: seeds in order up to the
  // first jammed one, so the result does not depend on the thread count.
  auto jammed = [&](std::size_t n) {
    const auto ns = static_cast<std::ptrdiff_t>(spec.seeds.size());
    std::vector<double> pressure(spec.seeds.size(), 0.0);
    std::vector<char> fits(spec.seeds.size(), 1);
#pragma omp parallel for schedule(dynamic, 1) if (ns > 1)
    for (std::ptrdiff_t k = 0; k < ns; ++k) {
      try {
        pressure[k] = prepare_packing(box, n, frictionless, p, spec.seeds[k], options).pressure;
      } catch (const std::invalid_argument&) {
        fits[k] = 0;  // the grains do not fit: far above jamming
      }
    }
    CalibrationProbe probe{n, false, 0.0};
    for (std::size_t k = 0; k < spec.seeds.size() && !probe.jammed; ++k) {
      probe.max_pressure = std::max(probe.max_pressure, pressure[k]);
      probe.jammed = !fits[k] || pressure[k] > spec.pressure_threshold;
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
