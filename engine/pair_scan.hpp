#pragma once
// Pass 1 of the pair forces: which listed pairs touch. Runs over the flat
// neighbour list, or over its pruned subset (the pairs within a small prune
// skin, a subsequence of the list), and appends the touching pairs, in list
// order, to a batch for the contact law; pairs that stopped touching lose
// their history here. As the pruned list keeps the list's order, both give the
// same batches, hence the same forces to the last bit.
// With AVX-512 (chosen at run time) eight pairs at a time: each partner's
// position loaded as one row of 32 bytes and the eight rows transposed
// (cheaper than three gathers of eight), one compare, compressed stores. Both paths do the same IEEE
// operations in the same order, so they select the same pairs and the
// trajectory does not depend on the CPU.
#include <cstdint>
#include <vector>

#include "engine/contact_batch.hpp"
#include "engine/vec.hpp"

namespace jamfarm {

// The pruned subset of the list: per pair its owner, partner and slot in the
// list, and what does not change until the next prune, stored so that each
// step loads it instead of gathering it: the image shift, both radii and
// the effective mass.
struct PrunedPairs {
  std::vector<std::uint32_t> owner, partner, slot;
  std::vector<double> sx, sy, sz, ri, rj, m_eff;
  std::size_t size() const { return slot.size(); }
};

struct PairScan {
  const Vec3* x;                 // every particle
  const double* radius;
  const double* inv_contact_mass;
  const std::uint32_t* owner;    // per listed pair: i
  const std::uint32_t* partner;  // per listed pair: j | image << NeighborList::kImageShift
  const Vec3* shift;             // the 27 periodic image shifts
  std::uint8_t* state;           // per listed pair: NeighborList::kTouching | kSliding
  Vec3* u_t;                     // per listed pair: tangential spring; null without friction
  // Null: scan the list (owner, partner above). Else scan this pruned subset;
  // its pair q is list pair slot[q] (which indexes state and u_t).
  const PrunedPairs* pruned = nullptr;
  // Particles in x; 0 (unknown) loads every owner's position as a row.
  std::size_t size = 0;
};

// Scans pairs from k on, until `end` or until the batch has fewer than
// kScanReserve free slots; returns where it stopped. Fills the batch's i, j,
// k (list slot), d, ri and rj, and m_eff when scanning a pruned subset.
constexpr int kScanReserve = 8;
std::uint32_t scan_pairs(const PairScan& s, std::uint32_t k, std::uint32_t end, ContactBatch& b);
// The portable path alone (the reference the tests hold the vector path to).
std::uint32_t scan_pairs_portable(const PairScan& s, std::uint32_t k, std::uint32_t end, ContactBatch& b);

// The pruned subset of the whole list (s.pruned null, pairs 0..end-1): the
// pairs closer than `cutoff`, in list order. Pairs left out that had a
// contact state lose it and their spring, as pass 1 would erase them (a pair
// beyond the cutoff, >= any R_i + R_j, does not touch).
void prune_pairs(const PairScan& s, std::uint32_t end, double cutoff, PrunedPairs& out);
void prune_pairs_portable(const PairScan& s, std::uint32_t end, double cutoff, PrunedPairs& out);

// Fills the batch's kinematics from its (i, j, k, ri, rj): relative velocity,
// the effective mass from the inverse contact masses (unless inv_contact_mass
// is null: the scan of a pruned subset gave it), and with friction (u_t not
// null) the spin term R_i omega_i + R_j omega_j and the stored springs.
// AVX-512 when available; the same IEEE operations either way. `size`:
// particles in v and omega (0: unknown, every owner loaded as a row).
void gather_kinematics(ContactBatch& b, const Vec3* v, const Vec3* omega, const double* inv_contact_mass,
                       const Vec3* u_t, std::size_t size);
void gather_kinematics_portable(ContactBatch& b, const Vec3* v, const Vec3* omega, const double* inv_contact_mass,
                                const Vec3* u_t);

}  // namespace jamfarm
