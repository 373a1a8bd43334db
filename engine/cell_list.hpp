#pragma once
// Bins particles into cells at least `cutoff` wide, so that every pair closer
// than the cutoff lies in the same or adjacent cells.
#include <array>
#include <cstdint>
#include <vector>

#include "engine/box.hpp"
#include "engine/vec.hpp"

namespace jamfarm {

class CellList {
 public:
  // Positions must already be wrapped into the box along periodic directions.
  // Throws std::invalid_argument when a periodic length holds fewer than three
  // cells (a pair would then have two images within the cutoff).
  void build(const Box& box, const std::vector<Vec3>& x, double cutoff);

  int nx() const { return n_[0]; }
  int ny() const { return n_[1]; }
  int nz() const { return n_[2]; }
  int cell_of(const Vec3& p) const;
  // Particles of cell c, as indices into x.
  const std::uint32_t* begin(int c) const { return members_.data() + start_[c]; }
  const std::uint32_t* end(int c) const { return members_.data() + start_[c + 1]; }

  // The 27 neighbours of cell c (itself included), each with the image code of
  // the periodic shift that brings its particles next to c's (see image_shift).
  struct Neighbor {
    int cell;
    std::uint8_t image;
  };
  int neighbors(int c, std::array<Neighbor, 27>& out) const;
  // Cell c itself (first) and the 13 "forward" neighbours: every pair of
  // distinct neighbouring cells appears in exactly one of these stencils.
  int half_neighbors(int c, std::array<Neighbor, 14>& out) const;

 private:
  std::array<int, 3> n_{1, 1, 1};
  std::array<double, 3> inv_size_{1, 1, 1};
  double zlo_ = 0;
  bool periodic_z_ = false;
  std::vector<std::uint32_t> start_, members_, cell_index_;
};

// Particles 0..n-1 of x ordered cell by cell (x fastest, then y, then z) in
// cells at least `cell` wide: neighbours in space become neighbours in memory.
std::vector<std::uint32_t> spatial_order(CellList& scratch, const Box& box, const std::vector<Vec3>& x, std::size_t n,
                                         double cell);

// Image code (sx+1) + 3(sy+1) + 9(sz+1) for shifts s in {-1, 0, 1}: the vector
// added to x_i - x_j to get the separation of i and j's nearest image.
inline Vec3 image_shift(const Box& box, int code) {
  const int sx = code % 3 - 1, sy = (code / 3) % 3 - 1, sz = code / 9 - 1;
  return {sx * box.lx, sy * box.ly, sz * box.lz};
}
constexpr std::uint8_t kNoShift = 13;

}  // namespace jamfarm
