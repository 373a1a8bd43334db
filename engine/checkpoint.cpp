// Exact binary checkpoints of an Engine: every array bit for bit, so that a run
// resumed from one continues exactly as the uninterrupted run would.
#include <cstring>
#include <string>
#include <istream>
#include <ostream>
#include <stdexcept>

#include "engine/binary_io.hpp"
#include "engine/engine.hpp"

namespace jamfarm {

namespace {
// The last two characters are the format's version: any change to the
// fields below (or to EngineOptions) bumps it. 05: EngineOptions gained
// adapt_prune_skin.
constexpr char kMagic[8] = {'J', 'F', 'C', 'K', 'P', 'T', '0', '5'};

// The structs written whole (io.pod): a change to one changes the format, so
// their sizes are pinned here, to be updated together with the version above
// (a checkpoint of the old layout read as the new one is garbage; one of
// another version is refused, and a run restarts from its packing).
static_assert(sizeof(EngineOptions) == 48, "EngineOptions changed: bump kMagic's version, then this size");
static_assert(sizeof(ModelParams) == 56, "ModelParams changed: bump kMagic's version, then this size");
static_assert(sizeof(Box) == 32, "Box changed: bump kMagic's version, then this size");

}  // namespace

// The checkpoint: each part by its own field list, in the order of the
// format; one list for both directions (io: BinaryWriter or BinaryReader).
template <class IO, class Self>
void Engine::checkpoint_fields(IO& io, Self& self) {
  io.pod(self.box_);
  io.pod(self.model_);
  io.pod(self.options_);
  ParticleArrays::fields(io, self.p_);
  PlateState::fields(io, self.plates_);
  io.pod(self.damping_);
  io.pod(self.backstop_low_);
  io.pod(self.backstop_high_);
  ListValidity::fields(io, self.built_);
  io.pod(self.contact_range_);
  io.pod(self.rebuild_requested_);
  io.pod(self.max_overlap_);
  io.pod(self.worst_pair_);
  io.pod(self.time_);
  io.pod(self.step_);
  NeighborList::fields(io, self.neighbors_);
}

void Engine::save_checkpoint(std::ostream& out) const {
  out.write(kMagic, sizeof kMagic);
  BinaryWriter w(out);
  checkpoint_fields(w, *this);
  if (!out) throw std::runtime_error("checkpoint: write failed");
}

Engine Engine::load_checkpoint(std::istream& in) {
  char magic[8];
  in.read(magic, sizeof magic);
  if (in && std::memcmp(magic, kMagic, 6) == 0 && std::memcmp(magic, kMagic, sizeof magic) != 0)
    throw CheckpointVersionError(std::string("checkpoint: written by another jamfarm (format ") +
                                 std::string(magic + 6, 2) + ", this one reads " + std::string(kMagic + 6, 2) + ")");
  if (!in || std::memcmp(magic, kMagic, sizeof magic) != 0) throw std::runtime_error("checkpoint: not a jamfarm engine checkpoint");
  Engine e;
  BinaryReader r(in);
  checkpoint_fields(r, e);
  e.update_owners();
  if (e.pruning()) e.prune_neighbors();
  return e;
}

}  // namespace jamfarm
