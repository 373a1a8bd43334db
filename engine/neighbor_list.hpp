#pragma once
// Verlet list of the pairs that may touch before the next rebuild, with the
// contact history stored per pair. Owners are the mobile grains; each grain's
// partners are the higher-numbered grains and every plate grain within
// cutoff = largest contact distance + skin, sorted by partner index (the
// carried-over history is merged by it). The trajectory depends on the skin and
// the rebuild times only through round-off: the order of the force sums and the
// re-wrapping of positions into the box.
#include <cstdint>
#include <utility>
#include <vector>

#include "engine/box.hpp"
#include "engine/cell_list.hpp"
#include "engine/pair_search.hpp"
#include "engine/vec.hpp"

namespace jamfarm {

// One touching pair carried across a rebuild (or into and out of a Scene):
// owner i < partner j, u_t the tangential spring of r_i - r_j.
struct PairRecord {
  std::uint32_t i, j;
  Vec3 u_t;
  std::uint8_t state;
};

class NeighborList {
 public:
  static constexpr int kImageShift = 27;  // partner index bits; image code above them
  static constexpr std::uint32_t kIndexMask = (1u << kImageShift) - 1;
  enum : std::uint8_t { kTouching = 1, kSliding = 2 };

  // Builds the list for owners 0..n_mobile-1 from wrapped positions, giving
  // every listed pair found in `carry` (sorted by (i, j)) its history.
  void build(const Box& box, const std::vector<Vec3>& x, std::size_t n_mobile, double cutoff,
             const std::vector<PairRecord>& carry);
  // The touching pairs, renumbered: grain g becomes grain_map[g] (plate grains,
  // numbered from grain_map.size() on, keep their numbers), each pair owned by
  // its lower new index (its spring negated when that flips) and sorted by (i, j).
  std::vector<PairRecord> touching(const std::vector<std::uint32_t>& grain_map) const;

  std::size_t owners() const { return start_.empty() ? 0 : start_.size() - 1; }
  std::size_t pairs() const { return partner_.size(); }
  std::uint32_t begin(std::size_t i) const { return start_[i]; }
  std::uint32_t end(std::size_t i) const { return start_[i + 1]; }
  std::uint32_t partner(std::uint32_t k) const { return partner_[k] & kIndexMask; }
  std::uint8_t image(std::uint32_t k) const { return static_cast<std::uint8_t>(partner_[k] >> kImageShift); }

  // Per-pair contact data, indexed like the pairs.
  std::vector<Vec3>& tangential() { return u_t_; }
  const std::vector<Vec3>& tangential() const { return u_t_; }
  std::vector<std::uint8_t>& state() { return state_; }
  const std::vector<std::uint8_t>& state() const { return state_; }

  const std::vector<std::uint32_t>& raw_start() const { return start_; }
  const std::vector<std::uint32_t>& raw_partner() const { return partner_; }
  // The list and its contact history, for exact checkpoints (io:
  // BinaryWriter or BinaryReader); the cell list is scratch, rebuilt.
  template <class IO, class Self>
  static void fields(IO& io, Self& self) {
    io.vec(self.start_);
    io.vec(self.partner_);
    io.vec(self.u_t_);
    io.vec(self.state_);
  }

 private:
  CellList cells_;
  std::vector<std::uint32_t> start_, partner_;
  std::vector<Vec3> u_t_;
  std::vector<std::uint8_t> state_;
  FoundPairs found_;  // scratch of build
  std::vector<std::uint32_t> fill_;
};

// Normalises and sorts pair records as NeighborList::build expects them.
void sort_pairs(std::vector<PairRecord>& pairs);

}  // namespace jamfarm
