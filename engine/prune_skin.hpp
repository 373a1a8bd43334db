#pragma once
// The prune skin in use (engine.hpp: EngineOptions::prune_skin): the full
// skin while prunes come often, half of it while they are rare. A thinner
// skin scans fewer pairs every step but needs more prunes (each a pass over
// the whole list), so the best one depends on how fast the packing moves
// (bench/README.md: half the skin is ~4-5% faster in jammed packings and
// slow flows, 4% slower in the LAMMPS harness' fast flow, a prune every ~11
// steps). The skin only decides which pairs that do not touch are scanned,
// so the forces, and the trajectory, are the same to the last bit either way.
#include <cstdint>

namespace jamfarm {

class PruneSkin {
 public:
  // A prune every kRare steps or fewer at the full skin: halve it; more
  // often than every kOften steps at half: back to the full skin (the gap
  // between the two keeps it from switching back and forth).
  static constexpr std::int64_t kRare = 100, kOften = 25;

  // The skin in use, of the full one (EngineOptions::prune_skin: read from
  // the options each time, so that an engine loaded from a checkpoint, whose
  // options are loaded, has it too).
  double now(double full) const { return halved_ ? 0.5 * full : full; }

  // The displacement rule asks for a prune at `step`: the skin for it
  // (unchanged unless `adapt`).
  void rule_prunes_at(std::int64_t step, bool adapt) {
    const std::int64_t since = step - last_;
    if (adapt && !halved_ && since >= kRare) halved_ = true;
    else if (adapt && halved_ && since < kOften) halved_ = false;
    last_ = step;
  }
  // A prune for another reason (a rebuild, new radii or masses): it says
  // nothing of how fast the packing moves.
  void other_prune_at(std::int64_t step) { last_ = step; }

 private:
  bool halved_ = false;
  std::int64_t last_ = 0;
};

}  // namespace jamfarm
