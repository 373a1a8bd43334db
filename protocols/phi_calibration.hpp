#pragma once
// The volume-fraction calibration of SI Eq. S1: the plates protrude into the
// gap, so the volume open to the grains is V = lx ly lz - dV. Find by bisection
// the largest N_max for which the preparation protocol at sigma = 0 still gives
// an unjammed (zero-pressure) packing, set phi(N_max) = phi_rcp = 0.645, and
// solve for dV. Every phi in a spec or an output then means N v0 / (V0 - dV).
#include <cstdint>
#include <functional>
#include <vector>

#include "engine/preparation.hpp"

namespace jamfarm {

struct CalibrationSpec {
  double phi_rcp = 0.645;  // random close packing of this protocol (Zhang & Makse 2005)
  std::vector<std::uint64_t> seeds{1, 2, 3};
  // Which N is "the maximum number of grains which is possible to enclose"
  // (SI): median, each seed's own N_max found by bisection and their median
  // taken (the lower middle one for an even count): the N at which half the
  // preparations jam, which converges with the box as phi_rcp does;
  // all_seeds, the largest N at which every seed is unjammed (the smallest
  // seed's N_max: biased low by the spread between seeds, the first catalogs').
  enum class Criterion { median, all_seeds };
  Criterion criterion = Criterion::median;
  double pressure_threshold = 1e-6;  // kn/D: a relaxed packing above it is jammed
  double phi_low = 0.58, phi_high = 0.74;  // nominal bracket searched
};

struct CalibrationProbe {
  std::uint64_t seed = 0;  // median criterion: the seed probed (all_seeds: 0, every seed)
  std::size_t n;
  bool jammed;
  double max_pressure;  // over the seeds, kn/D
  bool fits = true;     // false: the grains could not be packed at all (jammed, far above)
};

struct Calibration {
  std::size_t n_max = 0;       // largest unjammed N, by the criterion
  std::vector<std::size_t> seed_n_max;  // median criterion: each seed's own N_max, in seed order
  double dV = 0;               // D^3
  double phi_nominal_max = 0;  // N_max v0 / V0
  double phi_rcp = 0.645;
  std::vector<CalibrationProbe> probes;
};

// on_probe, if given, hears of each probe as it ends (one at a time, from
// whichever thread ran it): for progress lines.
using ProbeListener = std::function<void(const CalibrationProbe&)>;
Calibration calibrate_phi(const Box& box, const ModelParams& model, const PreparationSpec& prep,
                          const CalibrationSpec& spec = {}, const EngineOptions& options = {},
                          const ProbeListener& on_probe = {});

}  // namespace jamfarm
