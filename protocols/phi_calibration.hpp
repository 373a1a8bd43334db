#pragma once
// The volume-fraction calibration of SI Eq. S1: the plates protrude into the
// gap, so the volume open to the grains is V = lx ly lz - dV. Find by bisection
// the largest N_max for which the preparation protocol at sigma = 0 still gives
// an unjammed (zero-pressure) packing, set phi(N_max) = phi_rcp = 0.645, and
// solve for dV. Every phi in a spec or an output then means N v0 / (V0 - dV).
#include <cstdint>
#include <vector>

#include "engine/preparation.hpp"

namespace jamfarm {

struct CalibrationSpec {
  double phi_rcp = 0.645;  // random close packing of this protocol (Zhang & Makse 2005)
  std::vector<std::uint64_t> seeds{1, 2, 3};  // N is unjammed when every seed's packing is
  double pressure_threshold = 1e-6;  // kn/D: a relaxed packing above it is jammed
  double phi_low = 0.58, phi_high = 0.74;  // nominal bracket searched
};

struct CalibrationProbe {
  std::size_t n;
  bool jammed;
  double max_pressure;  // over the seeds, kn/D
};

struct Calibration {
  std::size_t n_max = 0;       // largest unjammed N
  double dV = 0;               // D^3
  double phi_nominal_max = 0;  // N_max v0 / V0
  double phi_rcp = 0.645;
  std::vector<CalibrationProbe> probes;
};

Calibration calibrate_phi(const Box& box, const ModelParams& model, const PreparationSpec& prep,
                          const CalibrationSpec& spec = {}, const EngineOptions& options = {});

}  // namespace jamfarm
