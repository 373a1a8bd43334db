#include "engine/cell_list.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace jamfarm {

void CellList::build(const Box& box, const std::vector<Vec3>& x, double cutoff) {
  periodic_z_ = box.periodic_z;
  auto count = [&](double len, const char* axis, bool periodic) {
    const int n = std::max(1, static_cast<int>(std::floor(len / cutoff)));
    if (periodic && n < 3)
      throw std::invalid_argument(std::string("box: l") + axis + " = " + std::to_string(len) +
                                  " holds fewer than 3 neighbour cells of " + std::to_string(cutoff) +
                                  " D (grain diameter + skin); make the box larger or the skin smaller");
    return n;
  };
  double zlo = 0, zhi = box.lz;
  if (!box.periodic_z) {
    zlo = zhi = x.empty() ? 0.0 : x[0].z();
    for (const auto& p : x) {
      zlo = std::min(zlo, p.z());
      zhi = std::max(zhi, p.z());
    }
    zhi += 1e-9;  // the highest particle falls inside the last cell
  }
  zlo_ = zlo;
  n_ = {count(box.lx, "x", true), count(box.ly, "y", true), count(zhi - zlo, "z", box.periodic_z)};
  inv_size_ = {n_[0] / box.lx, n_[1] / box.ly, n_[2] / (zhi - zlo)};

  const int ncell = n_[0] * n_[1] * n_[2];
  start_.assign(ncell + 1, 0);
  cell_index_.resize(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    cell_index_[i] = static_cast<std::uint32_t>(cell_of(x[i]));
    ++start_[cell_index_[i] + 1];
  }
  for (int c = 0; c < ncell; ++c) start_[c + 1] += start_[c];
  members_.resize(x.size());
  std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
  for (std::size_t i = 0; i < x.size(); ++i) members_[fill[cell_index_[i]]++] = static_cast<std::uint32_t>(i);
}

std::vector<std::uint32_t> spatial_order(CellList& scratch, const Box& box, const std::vector<Vec3>& x, std::size_t n,
                                         double cell) {
  scratch.build(box, x, cell);
  std::vector<std::uint32_t> order;
  order.reserve(n);
  const int ncell = scratch.nx() * scratch.ny() * scratch.nz();
  for (int c = 0; c < ncell; ++c)
    for (const std::uint32_t* p = scratch.begin(c); p != scratch.end(c); ++p)
      if (*p < n) order.push_back(*p);
  return order;
}

int CellList::cell_of(const Vec3& p) const {
  auto idx = [](double v, double inv, int n) { return std::clamp(static_cast<int>(v * inv), 0, n - 1); };
  const int ix = idx(p.x(), inv_size_[0], n_[0]);
  const int iy = idx(p.y(), inv_size_[1], n_[1]);
  const int iz = idx(p.z() - zlo_, inv_size_[2], n_[2]);
  return ix + n_[0] * (iy + n_[1] * iz);
}

int CellList::half_neighbors(int c, std::array<Neighbor, 14>& out) const {
  std::array<Neighbor, 27> all;
  neighbors(c, all);  // the full stencil, dz slowest then dy then dx, may skip out-of-range z layers
  const int ix = c % n_[0], iy = (c / n_[0]) % n_[1], iz = c / (n_[0] * n_[1]);
  int m = 0;
  out[m++] = {c, kNoShift};
  int k = 0;
  for (int dz = -1; dz <= 1; ++dz) {
    const int jz = iz + dz;
    if ((jz < 0 || jz >= n_[2]) && (!periodic_z_ || n_[2] < 3)) continue;  // layer absent from `all`
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx, ++k) {
        const bool forward = dz > 0 || (dz == 0 && (dy > 0 || (dy == 0 && dx > 0)));
        if (forward) out[m++] = all[k];
      }
  }
  (void)ix;
  (void)iy;
  return m;
}

int CellList::neighbors(int c, std::array<Neighbor, 27>& out) const {
  const int ix = c % n_[0], iy = (c / n_[0]) % n_[1], iz = c / (n_[0] * n_[1]);
  int m = 0;
  for (int dz = -1; dz <= 1; ++dz) {
    int jz = iz + dz, sz = 0;
    if (jz < 0 || jz >= n_[2]) {
      if (!periodic_z_ || n_[2] < 3) continue;
      // Crossing the low face: the neighbour's particles sit at the top, so the
      // separation x_i - x_j ~ -lz needs +lz added (the image code negates
      // the crossing, as for x below), and vice versa.
      sz = jz < 0 ? -1 : 1;
      jz = (jz + n_[2]) % n_[2];
    }
    for (int dy = -1; dy <= 1; ++dy) {
      int jy = iy + dy, sy = 0;
      if (jy < 0) { jy += n_[1]; sy = -1; }
      if (jy >= n_[1]) { jy -= n_[1]; sy = 1; }
      for (int dx = -1; dx <= 1; ++dx) {
        int jx = ix + dx, sx = 0;
        if (jx < 0) { jx += n_[0]; sx = -1; }
        if (jx >= n_[0]) { jx -= n_[0]; sx = 1; }
        // j in a cell across the low x face (jx wrapped from -1) has x near lx:
        // x_i - x_j ~ -lx, so the shift to add is +lx.
        out[m++] = {jx + n_[0] * (jy + n_[1] * jz),
                    static_cast<std::uint8_t>((1 - sx) + 3 * (1 - sy) + 9 * (1 - sz))};
      }
    }
  }
  return m;
}

}  // namespace jamfarm
