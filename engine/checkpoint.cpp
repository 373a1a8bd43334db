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
// fields below (or to EngineOptions) bumps it.
constexpr char kMagic[8] = {'J', 'F', 'C', 'K', 'P', 'T', '0', '4'};

}  // namespace

// One list of the members, used by both directions, so save and load cannot drift apart.
#define JAMFARM_CHECKPOINT_FIELDS(io, self)                                                                      \
  io.pod(self.box_);                                                                                          \
  io.pod(self.model_);                                                                                          \
  io.pod(self.options_);                                                                                        \
  io.pod(self.n_);                                                                                              \
  io.pod(self.nb_);                                                                                             \
  io.pod(self.nt_);                                                                                             \
  io.pod(self.first_top_);                                                                                      \
  io.vec(self.x_);                                                                                              \
  io.vec(self.v_);                                                                                              \
  io.vec(self.omega_);                                                                                          \
  io.vec(self.f_);                                                                                              \
  io.vec(self.torque_);                                                                                         \
  io.vec(self.radius_);                                                                                         \
  io.vec(self.inv_contact_mass_);                                                                               \
  io.vec(self.mass_);                                                                                           \
  io.vec(self.inv_mass_);                                                                                       \
  io.vec(self.inv_inertia_);                                                                                    \
  io.vec(self.id_);                                                                                            \
  io.vec(self.slot_);                                                                                          \
  io.vec(self.identity_);                                                                                      \
  io.vec(self.bottom_ref_);                                                                                     \
  io.vec(self.top_ref_);                                                                                        \
  io.vec(self.top_grain_mass_);                                                                                 \
  io.vec(self.bottom_mass_);                                                                                    \
  io.pod(self.plate_mass_);                                                                                     \
  io.pod(self.plate_x_);                                                                                        \
  io.pod(self.plate_v_);                                                                                        \
  io.pod(self.plate_force_);                                                                                    \
  io.pod(self.top_frozen_);                                                                                     \
  io.pod(self.sigma_);                                                                                          \
  io.pod(self.damping_);                                                                                        \
  io.pod(self.backstop_low_);                                                                                   \
  io.pod(self.backstop_high_);                                                                                  \
  ListValidity::fields(io, self.built_);                                                                   \
  io.pod(self.contact_range_);                                                                                  \
  io.pod(self.rebuild_requested_);                                                                              \
  io.pod(self.max_overlap_);                                                                                    \
  io.pod(self.worst_pair_);                                                                                     \
  io.pod(self.time_);                                                                                           \
  io.pod(self.step_);

void Engine::save_checkpoint(std::ostream& out) const {
  out.write(kMagic, sizeof kMagic);
  BinaryWriter w(out);
  JAMFARM_CHECKPOINT_FIELDS(w, (*this))
  NeighborList::fields(w, neighbors_);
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
  JAMFARM_CHECKPOINT_FIELDS(r, e)
  NeighborList::fields(r, e.neighbors_);
  e.update_owners();
  if (e.pruning()) e.prune_neighbors();
  return e;
}

#undef JAMFARM_CHECKPOINT_FIELDS

}  // namespace jamfarm
