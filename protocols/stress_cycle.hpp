#pragma once
// Stress cycle (shared/physics.md, "Run protocols" 2): sigma ramped slowly
// from 0 to its value and back to 0; the residual displacement of the top plate
// is the slip Delta L (> 0 below phi_J3, 0 above it).
#include "engine/engine.hpp"
#include "protocols/protocol_spec.hpp"
#include "protocols/run_outcome.hpp"

namespace jamfarm {

// `stop`, when set, abandons the cycle (StopRequested): it cannot checkpoint.
RunOutcome run_stress_cycle(const Scene& packing, const CycleSpec& spec, const EngineOptions& options = {},
                            const std::atomic<bool>* stop = nullptr);

}  // namespace jamfarm
