#pragma once
// Pass 1 of the pair forces: which listed pairs touch. Runs over the flat
// neighbour list and appends the touching pairs, in list order, to a batch
// for the contact law; pairs that stopped touching lose their history here.
// With AVX-512 (chosen at run time) eight pairs at a time: gathered
// positions, one compare, compressed stores. Both paths do the same IEEE
// operations in the same order, so they select the same pairs and the
// trajectory does not depend on the CPU.
#include <cstdint>

#include "engine/contact_batch.hpp"
#include "engine/vec.hpp"

namespace jamfarm {

struct PairScan {
  const Vec3* x;                 // every particle
  const double* radius;
  const std::uint32_t* owner;    // per listed pair: i
  const std::uint32_t* partner;  // per listed pair: j | image << NeighborList::kImageShift
  const Vec3* shift;             // the 27 periodic image shifts
  std::uint8_t* state;           // per listed pair: NeighborList::kTouching | kSliding
  Vec3* u_t;                     // per listed pair: tangential spring; null without friction
};

// Scans pairs from k on, until `end` or until the batch has fewer than
// kScanReserve free slots; returns where it stopped.
constexpr int kScanReserve = 8;
std::uint32_t scan_pairs(const PairScan& s, std::uint32_t k, std::uint32_t end, ContactBatch& b);
// The portable path alone (the reference the tests hold the vector path to).
std::uint32_t scan_pairs_portable(const PairScan& s, std::uint32_t k, std::uint32_t end, ContactBatch& b);

// Fills the batch's kinematics from its (i, j, k): relative velocity, the
// effective mass from the inverse contact masses, and with friction (u_t not
// null) the spin term R_i omega_i + R_j omega_j and the stored springs.
// AVX-512 when available; the same IEEE operations either way.
void gather_kinematics(ContactBatch& b, const Vec3* v, const Vec3* omega, const double* radius,
                       const double* inv_contact_mass, const Vec3* u_t);
void gather_kinematics_portable(ContactBatch& b, const Vec3* v, const Vec3* omega, const double* radius,
                                const double* inv_contact_mass, const Vec3* u_t);

}  // namespace jamfarm
