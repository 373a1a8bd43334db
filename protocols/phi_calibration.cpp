#include "protocols/phi_calibration.hpp"

#include <algorithm>
#include <exception>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace jamfarm {

namespace {

// The preparation at sigma = 0 of N grains, seed by seed: jammed when the
// relaxed packing presses on the plates (in a box periodic in z: its virial
// pressure), or the grains do not fit at all.
struct Prober {
  const Box& box;
  const ModelParams& frictionless;
  const PreparationSpec& prep;
  const CalibrationSpec& spec;
  const EngineOptions& options;
  const ProbeListener& on_probe;
  CalibrationProbe probe(std::size_t n, std::uint64_t seed) const {
    CalibrationProbe p{seed, n, false, 0.0};
    try {
      p.max_pressure = prepare_packing(box, n, frictionless, prep, seed, options).pressure;
      p.jammed = p.max_pressure > spec.pressure_threshold;
    } catch (const PackingNotMade&) {
      p.jammed = true;  // the grains do not fit (far above jamming) or do not come to rest
      p.fits = false;
    }
    if (on_probe) {
#pragma omp critical(jamfarm_calibration_probe)
      on_probe(p);
    }
    return p;
  }
};

// The error of the first seed that failed (seed order: the same whatever the
// thread count), once every seed's search has ended.
void rethrow_first(const std::vector<std::exception_ptr>& failed) {
  for (const auto& e : failed)
    if (e) std::rethrow_exception(e);
}

// Nominal phi of the lower end of the bracket: the spec's, lowered in steps
// while it is still jammed (plates that protrude far fill much of the gap).
constexpr double kBracketStep = 0.04, kLowestPhi = 0.30;

// The largest N at which `jammed(N)` is false: a lower end found by stepping
// nominal phi down from phi_low (to kLowestPhi at most), then a bisection up
// to hi. lo is the answer when bracketed, else the last lower end tried.
struct Bisection {
  bool bracketed;
  std::size_t lo;
};
template <class Jammed>
Bisection largest_unjammed(const Box& box, const GrainSizes& sizes, double phi_low, std::size_t hi, Jammed&& jammed) {
  std::size_t lo = grains_for_phi(box, phi_low, 0, sizes);
  bool low_jammed;
  while ((low_jammed = jammed(lo)) && phi_low - kBracketStep >= kLowestPhi) {
    phi_low -= kBracketStep;
    lo = grains_for_phi(box, phi_low, 0, sizes);
  }
  if (low_jammed || !jammed(hi)) return {false, lo};
  while (hi - lo > 1) {
    const std::size_t mid = lo + (hi - lo) / 2;
    (jammed(mid) ? hi : lo) = mid;
  }
  return {true, lo};
}

}  // namespace

Calibration calibrate_phi(const Box& box, const ModelParams& model, const PreparationSpec& prep,
                          const CalibrationSpec& spec, const EngineOptions& options, const ProbeListener& on_probe) {
  if (spec.seeds.empty()) throw std::invalid_argument("phi calibration: no seeds");
  ModelParams frictionless = model;
  frictionless.mu = 0;  // sigma = 0 and the frictionless protocol: the seeds' mu plays no role
  PreparationSpec p = prep;
  p.variant = PreparationSpec::Variant::no_friction;
  const Prober prober{box, frictionless, p, spec, options, on_probe};
  const GrainSizes& sizes = p.sizes;
  Calibration c;
  c.phi_rcp = spec.phi_rcp;
  auto not_bracketed = [&](std::size_t lo, std::size_t hi) {
    std::ostringstream os;
    os << "phi calibration: jamming of the frictionless protocol is not bracketed by nominal phi "
       << phi_of_grains(box, lo, 0, sizes) << " (N = " << lo << ") and " << spec.phi_high << " (N = " << hi << ")";
    return std::runtime_error(os.str());
  };
  const std::size_t hi0 = grains_for_phi(box, spec.phi_high, 0, sizes);

  if (spec.criterion == CalibrationSpec::Criterion::all_seeds) {
    // One bisection; a probe prepares every seed (in parallel, OpenMP) and is
    // read as the serial search would: seeds in order up to the first jammed
    // one, so the result does not depend on the thread count.
    auto jammed = [&](std::size_t n) {
      const auto ns = static_cast<std::ptrdiff_t>(spec.seeds.size());
      std::vector<CalibrationProbe> each(spec.seeds.size());
      std::vector<std::exception_ptr> failed(spec.seeds.size());
#pragma omp parallel for schedule(dynamic, 1) if (ns > 1)
      for (std::ptrdiff_t k = 0; k < ns; ++k) {
        try {
          each[k] = prober.probe(n, spec.seeds[k]);
        } catch (...) {
          failed[k] = std::current_exception();  // an exception must not leave the parallel region
        }
      }
      rethrow_first(failed);
      CalibrationProbe probe{0, n, false, 0.0};
      for (std::size_t k = 0; k < each.size() && !probe.jammed; ++k) {
        probe.max_pressure = std::max(probe.max_pressure, each[k].max_pressure);
        probe.jammed = each[k].jammed;
        probe.fits = each[k].fits;
      }
      c.probes.push_back(probe);
      return probe.jammed;
    };
    const Bisection b = largest_unjammed(box, sizes, spec.phi_low, hi0, jammed);
    if (!b.bracketed) throw not_bracketed(b.lo, hi0);
    c.n_max = b.lo;
  } else {
    // Each seed's own bisection, the seeds in parallel (each search serial:
    // the result does not depend on the thread count), then the median.
    const auto ns = static_cast<std::ptrdiff_t>(spec.seeds.size());
    std::vector<std::vector<CalibrationProbe>> probes(spec.seeds.size());
    std::vector<std::size_t> n_max(spec.seeds.size(), 0);
    std::vector<char> bracketed(spec.seeds.size(), 1);
    std::vector<std::exception_ptr> failed(spec.seeds.size());
#pragma omp parallel for schedule(dynamic, 1) if (ns > 1)
    for (std::ptrdiff_t k = 0; k < ns; ++k) {
      auto jammed = [&](std::size_t n) {
        probes[k].push_back(prober.probe(n, spec.seeds[k]));
        return probes[k].back().jammed;
      };
      try {
        const Bisection b = largest_unjammed(box, sizes, spec.phi_low, hi0, jammed);
        bracketed[k] = b.bracketed;
        if (b.bracketed) n_max[k] = b.lo;
      } catch (...) {
        failed[k] = std::current_exception();
      }
    }
    rethrow_first(failed);
    for (std::size_t k = 0; k < spec.seeds.size(); ++k) {
      if (!bracketed[k]) throw not_bracketed(grains_for_phi(box, kLowestPhi, 0, sizes), hi0);
      c.probes.insert(c.probes.end(), probes[k].begin(), probes[k].end());
    }
    c.seed_n_max = n_max;
    std::vector<std::size_t> sorted = n_max;
    std::sort(sorted.begin(), sorted.end());
    c.n_max = sorted[(sorted.size() - 1) / 2];  // the lower middle one for an even count
  }
  c.phi_nominal_max = phi_of_grains(box, c.n_max, 0, sizes);
  c.dV = box.volume() - sizes.volume(c.n_max) / spec.phi_rcp;
  return c;
}

}  // namespace jamfarm
