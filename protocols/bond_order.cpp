#include "protocols/bond_order.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <numbers>

#include "engine/cell_list.hpp"

namespace jamfarm {

BondOrder bond_order_q6(const Scene& s, double bond_length) {
  BondOrder out;
  const auto& x = s.grains.x;
  CellList cells;
  Box box = s.box;
  cells.build(box, x, bond_length);
  std::array<CellList::Neighbor, 27> nb;
  std::array<std::complex<double>, 7> q{};  // m = 0..6; m < 0 follow by symmetry
  const double cut2 = bond_length * bond_length;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const int m = cells.neighbors(cells.cell_of(x[i]), nb);
    for (int c = 0; c < m; ++c) {
      const Vec3 shift = image_shift(box, nb[c].image);
      for (const std::uint32_t* p = cells.begin(nb[c].cell); p != cells.end(nb[c].cell); ++p) {
        if (*p <= i) continue;
        const Vec3 d = x[i] - x[*p] + shift;
        const double r2 = d.squaredNorm();
        if (r2 >= cut2) continue;
        const double r = std::sqrt(r2);
        const double theta = std::acos(std::clamp(d.z() / r, -1.0, 1.0)), phi = std::atan2(d.y(), d.x());
        // Y_6m(theta, phi) = sph_legendre(6, m, theta) e^{i m phi}; a bond and
        // its reverse have the same Y_6m (even l), so each is counted once.
        for (int mm = 0; mm <= 6; ++mm)
          q[mm] += std::sph_legendre(6, mm, theta) * std::polar(1.0, mm * phi);
        ++out.bonds;
      }
    }
  }
  if (out.bonds == 0) return out;
  double sum = std::norm(q[0]);
  for (int mm = 1; mm <= 6; ++mm) sum += 2 * std::norm(q[mm]);  // |q_{6,-m}| = |q_{6,m}|
  const double nb2 = static_cast<double>(out.bonds) * static_cast<double>(out.bonds);
  out.q6 = std::sqrt(4 * std::numbers::pi / 13 * sum / nb2);
  return out;
}

}  // namespace jamfarm
