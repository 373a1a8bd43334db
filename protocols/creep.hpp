#pragma once
// Creep at constant shear stress (shared/physics.md, "Run protocols" 1).
#include "engine/engine.hpp"
#include "protocols/protocol_spec.hpp"
#include "protocols/run_outcome.hpp"

namespace jamfarm {

// Runs the creep protocol on a prepared packing (its model's mu is used).
// A plate runaway is an outcome (regime runaway); any other blow-up is thrown
// as EngineError.
RunOutcome run_creep(const Scene& packing, const CreepSpec& spec, const EngineOptions& options = {});

// The same, continuing an engine the caller owns (the modulus protocol goes on
// from the jammed state). Leaves the engine where the run stopped.
RunOutcome run_creep(Engine& engine, const CreepSpec& spec);

}  // namespace jamfarm
