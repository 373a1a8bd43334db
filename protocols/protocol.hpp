#pragma once
// The run protocols by name, the one dispatch from a protocol to its run,
// shared by the farm (scheduler/task_runner.cpp) and `jamfarm run-one`, and
// how long each runs at most (for the plan's cost). Adding a protocol:
// protocol_spec.hpp.
#include <atomic>
#include <functional>
#include <optional>
#include <string>
#include <string_view>

#include "engine/engine.hpp"
#include "engine/scene.hpp"
#include "protocols/protocol_spec.hpp"
#include "protocols/run_outcome.hpp"

namespace jamfarm {

const char* to_string(Protocol p);
std::string protocol_names();  // "creep, cycle, modulus"
// Throws std::invalid_argument naming the protocols there are.
Protocol protocol_from_string(std::string_view name);

// The simulated time protocol p runs at most, at stress sigma, in tau.
double longest_run(Protocol p, const ProtocolSpecs& specs, double sigma);

// How a creep run is checkpointed (the farm's runs; run-one has none): the
// bytes of the last checkpoint to continue from, and where a new one goes
// (with the run's simulated time), every `every_minutes` and on a stop.
struct CreepCheckpoints {
  std::optional<std::string> resume_from;
  std::function<void(const std::string& bytes, double sim_time)> save;
  double every_minutes = 10;
};

// Runs protocol p from the packing (its model's mu is the run's) at stress
// sigma (a cycle's peak), each protocol's spec taken from `specs` (their own
// sigma ignored). Returns nothing when `stop` was set and the run stopped:
// a checkpointed creep run saved a checkpoint first; the others start again.
// Throws with the reason when the run fails.
std::optional<RunOutcome> run_protocol(Protocol p, const Scene& packing, double sigma, const ProtocolSpecs& specs,
                                       const EngineOptions& options, const std::atomic<bool>* stop = nullptr,
                                       const CreepCheckpoints* checkpoints = nullptr);

}  // namespace jamfarm
