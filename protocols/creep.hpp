#pragma once
// Creep at constant shear stress (shared/physics.md, "Run protocols" 1).
#include <iosfwd>
#include <memory>

#include "engine/engine.hpp"
#include "protocols/bond_order.hpp"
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

// The creep run as a resumable object: advance it in chunks, checkpoint it
// (with its engine) at any chunk boundary, and a run resumed from a
// checkpoint ends exactly as the uninterrupted one.
class CreepRun {
 public:
  CreepRun(Engine& engine, const CreepSpec& spec);
  ~CreepRun();
  // Advances by at most `samples` sample intervals; true when the run is over.
  bool advance(std::int64_t samples);
  // After advance() returned true: classify, unload if asked, and report.
  RunOutcome finish();
  double time() const;  // tau since the run began

  // The protocol's state (not the engine's: save that with Engine::save_checkpoint).
  void save(std::ostream& out) const;
  void load(std::istream& in);

 private:
  // Measures the order now (of `now` if given: the engine's current scene),
  // updates the run's maxima and the time it was first found ordered.
  LocalOrder check_order(const Scene* now = nullptr);
  // finish()'s parts: the regime from how the run stopped (true if it
  // jammed), the order and profile at the end, the unloading test.
  bool classify(RunOutcome& out);
  void record_order(RunOutcome& out);
  void unload(RunOutcome& out);
  struct State;
  Engine& e_;
  CreepSpec spec_;
  std::unique_ptr<State> s_;
};

}  // namespace jamfarm
