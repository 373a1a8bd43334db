#include "protocols/bond_order.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <functional>
#include <numbers>

#include "engine/cell_list.hpp"

namespace jamfarm {

namespace {

// Y_6m for m = 0..6 (m < 0 follow by symmetry); a bond and its reverse have
// the same Y_6m (even l), so each bond is counted once, for both grains.
using Harmonics = std::array<std::complex<double>, 7>;

void add_harmonics(const Vec3& d, double r, Harmonics& q) {
  const double theta = std::acos(std::clamp(d.z() / r, -1.0, 1.0)), phi = std::atan2(d.y(), d.x());
  for (int m = 0; m <= 6; ++m) q[m] += std::sph_legendre(6, m, theta) * std::polar(1.0, m * phi);
}

// sum over m = -6..6 of a_m conj(b_m), for vectors with a_{-m} = (-1)^m conj(a_m).
double dot(const Harmonics& a, const Harmonics& b) {
  double s = (a[0] * std::conj(b[0])).real();
  for (int m = 1; m <= 6; ++m) s += 2 * (a[m] * std::conj(b[m])).real();
  return s;
}

// Calls bond(i, j, d, r) once for every pair of grains closer than
// bond_length times their mean diameter (d = x_i - x_j, nearest image).
void for_each_bond(const Scene& s, double bond_length,
                   const std::function<void(std::size_t, std::size_t, const Vec3&, double)>& bond) {
  const auto& x = s.grains.x;
  const auto& dia = s.grains.diameter;
  double largest = 0;
  for (double d : dia) largest = std::max(largest, d);
  CellList cells;
  cells.build(s.box, x, bond_length * largest);
  std::array<CellList::Neighbor, 27> nb;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const int m = cells.neighbors(cells.cell_of(x[i]), nb);
    for (int c = 0; c < m; ++c) {
      const Vec3 shift = image_shift(s.box, nb[c].image);
      for (const std::uint32_t* p = cells.begin(nb[c].cell); p != cells.end(nb[c].cell); ++p) {
        if (*p <= i) continue;
        const Vec3 d = x[i] - x[*p] + shift;
        const double cut = bond_length * 0.5 * (dia[i] + dia[*p]);
        const double r2 = d.squaredNorm();
        if (r2 >= cut * cut) continue;
        bond(i, *p, d, std::sqrt(r2));
      }
    }
  }
}

}  // namespace

BondOrder bond_order_q6(const Scene& s, double bond_length) {
  BondOrder out;
  Harmonics q{};
  for_each_bond(s, bond_length, [&](std::size_t, std::size_t, const Vec3& d, double r) {
    add_harmonics(d, r, q);
    ++out.bonds;
  });
  if (out.bonds == 0) return out;
  const double nb2 = static_cast<double>(out.bonds) * static_cast<double>(out.bonds);
  out.q6 = std::sqrt(4 * std::numbers::pi / 13 * dot(q, q) / nb2);
  return out;
}

LocalOrder local_order(const Scene& s, int layers, double bond_length) {
  constexpr double kSolidBond = 0.7;  // q6(i).q6(j)* above this: a solid-like bond
  constexpr int kSolidBonds = 7;      // grains with at least this many are solid-like
  const std::size_t n = s.grains.size();
  LocalOrder out;
  out.layer_solid.assign(static_cast<std::size_t>(std::max(layers, 1)), 0.0);
  if (n == 0) return out;
  std::vector<Harmonics> q(n, Harmonics{});
  std::vector<std::pair<std::uint32_t, std::uint32_t>> bonds;
  for_each_bond(s, bond_length, [&](std::size_t i, std::size_t j, const Vec3& d, double r) {
    Harmonics y{};
    add_harmonics(d, r, y);
    for (int m = 0; m <= 6; ++m) {
      q[i][m] += y[m];
      q[j][m] += y[m];
    }
    bonds.emplace_back(static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(j));
  });
  for (auto& qi : q) {  // normalised: the bond count and the scale drop out
    const double norm = std::sqrt(dot(qi, qi));
    if (norm > 0)
      for (auto& c : qi) c /= norm;
  }
  std::vector<int> solid_bonds(n, 0);
  for (const auto& [i, j] : bonds)
    if (dot(q[i], q[j]) > kSolidBond) {
      ++solid_bonds[i];
      ++solid_bonds[j];
    }
  std::vector<double> in_layer(out.layer_solid.size(), 0.0);
  std::size_t solid = 0;
  const double lz = s.box.lz;
  for (std::size_t i = 0; i < n; ++i) {
    const double f = std::clamp(s.grains.x[i].z() / lz, 0.0, 1.0 - 1e-12);
    const auto layer = static_cast<std::size_t>(f * static_cast<double>(in_layer.size()));
    in_layer[layer] += 1;
    if (solid_bonds[i] >= kSolidBonds) {
      ++solid;
      out.layer_solid[layer] += 1;
    }
  }
  out.solid_fraction = static_cast<double>(solid) / static_cast<double>(n);
  for (std::size_t k = 0; k < in_layer.size(); ++k) {
    out.layer_solid[k] = in_layer[k] > 0 ? out.layer_solid[k] / in_layer[k] : 0.0;
    out.max_layer_solid = std::max(out.max_layer_solid, out.layer_solid[k]);
  }
  return out;
}

}  // namespace jamfarm
