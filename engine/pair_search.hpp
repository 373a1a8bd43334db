#pragma once
// The search of a neighbour-list build: every pair of particles in the same or
// neighbouring cells (the half stencil, so each pair once) closer than the
// cutoff, plate-plate pairs left out, each recorded under its owner (the
// grain, or the lower grain) with its partner and image code packed as in
// NeighborList (partner | image << kImageShift). In cell order: the order
// found does not matter to the list (it sorts each owner's partners), but
// both paths keep it, so their outputs can be compared whole.
// With AVX-512 (chosen at run time) eight candidates at a time from copies of
// the positions in cell order, so that a cell's candidates are contiguous
// loads; the same IEEE operations as the portable path, so the same pairs.
#include <array>
#include <cstdint>
#include <vector>

#include "engine/cell_list.hpp"
#include "engine/vec.hpp"

namespace jamfarm {

struct FoundPairs {
  std::vector<std::uint32_t> owner, partner;  // their sizes: the most they held (scratch)
  std::size_t size = 0;                      // the pairs found
  std::vector<double> x, y, z;                // scratch: positions in cell order
};

// Particles >= n_mobile are plate grains. `shift`: the 27 image shifts.
void search_pairs(const CellList& cells, const std::vector<Vec3>& x, std::size_t n_mobile, double cutoff,
                  const std::array<Vec3, 27>& shift, FoundPairs& out);
// The portable path alone (the reference the tests hold the vector path to).
void search_pairs_portable(const CellList& cells, const std::vector<Vec3>& x, std::size_t n_mobile, double cutoff,
                           const std::array<Vec3, 27>& shift, FoundPairs& out);

}  // namespace jamfarm
