#pragma once
// One unit of farm work, run without the catalog: prepare a packing, or run a
// task from its packing (and checkpoint). The OpenMP farm feeds these from
// the catalog in-process; an MPI worker feeds them from rank 0's messages.
#include <atomic>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "catalog/catalog.hpp"
#include "engine/engine.hpp"

namespace jamfarm {

// A prepared packing as the catalog stores it.
struct PackingResult {
  std::string scene_json;
  nlohmann::json meta;  // grains, phi, phi_nominal, pressure, Z, steps
};
// `stop`, when set, abandons it (StopRequested).
PackingResult prepare_packing(const nlohmann::json& packing_params, const EngineOptions& options,
                              const std::atomic<bool>* stop = nullptr);

struct TaskInput {
  TaskRecord task;
  std::string packing;                    // scene JSON of its packing
  std::optional<std::string> checkpoint;  // bytes of its last checkpoint, if any
};

struct TaskResult {
  bool interrupted = false;  // stopped on request after saving a checkpoint
  nlohmann::json outcome;    // when not interrupted
  nlohmann::json series;
};

// Called with a checkpoint's bytes and its simulated time: store it.
using CheckpointSink = std::function<void(const std::string& bytes, double sim_time)>;

// Runs one task (its parameters are a one-point spec) from its packing,
// resuming its checkpoint if it has one, saving one every checkpoint_minutes
// and when `stop` is set. Throws with the reason on failure.
TaskResult run_task(const TaskInput& input, const CheckpointSink& save, const std::atomic<bool>* stop);

// Who does the farm's work: the engine (the functions above) unless a test
// puts a stand-in with known answers in its place.
struct TaskExecutor {
  virtual ~TaskExecutor() = default;
  virtual PackingResult prepare(const nlohmann::json& packing_params, const EngineOptions& options,
                                const std::atomic<bool>* stop) = 0;
  virtual TaskResult run(const TaskInput& input, const CheckpointSink& save, const std::atomic<bool>* stop) = 0;
};

}  // namespace jamfarm
