#pragma once
// Shear modulus (shared/physics.md, "Run protocols" 3; SI "Measure of the
// shear modulus G"): on a packing jammed under sigma, a perturbing in-plane
// stress d_sigma in direction theta is added; the plate's displacement dr from
// the unperturbed position gives the strain eps = |dr| / h and G = d_sigma / eps.
// theta sweeps 0..2 pi (first theta = 0, then increasing; a first sweep
// trains the packing, the second is measured, dr taken from the centre of its
// closed loop); the anisotropy is xi(theta) = (|dr(theta)| - <|dr|>) / <|dr|>.
#include "engine/engine.hpp"
#include "protocols/protocol_spec.hpp"
#include "protocols/run_outcome.hpp"

namespace jamfarm {

// A packing that does not jam under sigma flows: G = 0 and regime flow.
// `stop`, when set, abandons the sweep (StopRequested): it cannot checkpoint.
RunOutcome run_shear_modulus(const Scene& packing, const ModulusSpec& spec, const EngineOptions& options = {},
                             const std::atomic<bool>* stop = nullptr);

}  // namespace jamfarm
