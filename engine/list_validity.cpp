#include "engine/list_validity.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "engine/max_chains.hpp"

namespace jamfarm {

void ListValidity::reset(const std::vector<Vec3>& x, std::size_t n, std::size_t first_top, const Vec2& plate_x,
                         double contact_range) {
  x0_.assign(x.begin(), x.begin() + static_cast<std::ptrdiff_t>(n));
  n_ = n;
  first_top_ = first_top;
  count_ = x.size();
  plate_x0_ = plate_x;
  range0_ = contact_range;
  sz_ = szz_ = top_sz_ = 0;
  bottom_zmin_ = top_zmin_ = std::numeric_limits<double>::max();
  bottom_zmax_ = top_zmax_ = std::numeric_limits<double>::lowest();
  for (std::size_t k = 0; k < x.size(); ++k) {
    const double z = x[k].z();
    sz_ += z;
    szz_ += z * z;
    if (k >= first_top) {
      top_zmin_ = std::min(top_zmin_, z);
      top_zmax_ = std::max(top_zmax_, z);
      top_sz_ += z;
    } else if (k >= n) {
      bottom_zmin_ = std::min(bottom_zmin_, z);
      bottom_zmax_ = std::max(bottom_zmax_, z);
    }
  }
}

double ListValidity::approach_bound(double max_grain_displacement2, const Vec2& plate_x, double contact_range) const {
  const double moved = std::max(std::sqrt(max_grain_displacement2), (plate_x - plate_x0_).norm());
  return 2.0 * moved + (contact_range - range0_);
}

bool ListValidity::exceeded(const std::vector<Vec3>& x, double max_grain_displacement2, const Vec2& plate_x,
                            double contact_range, double skin, bool periodic_z, bool shear_aware) const {
  if (approach_bound(max_grain_displacement2, plate_x, contact_range) <= skin) return false;
  if (!shear_aware || periodic_z) return true;
  return shear_bound_exceeded(x, plate_x, contact_range - range0_, skin);
}

bool ListValidity::shear_bound_exceeded(const std::vector<Vec3>& x, const Vec2& plate_x, double growth,
                                        double skin) const {
  const std::size_t nb = first_top_ - n_, nt = count_ - first_top_;
  const Vec2 dp = plate_x - plate_x0_;
  Vec2 s_d = static_cast<double>(nt) * dp, s_dz = top_sz_ * dp;
  for (std::size_t i = 0; i < n_; ++i) {
    const Vec3 d = x[i] - x0_[i];
    const double z0 = x0_[i].z();
    s_d += d.head<2>();
    s_dz += z0 * d.head<2>();
  }
  const double count = static_cast<double>(count_);
  const double det = count * szz_ - sz_ * sz_;
  if (!(det > 0)) return true;
  const Vec2 a = (count * s_dz - sz_ * s_d) / det;
  const Vec2 b = (s_d - sz_ * a) / count;
  double r2 = max_over(n_, [&](std::size_t i) {
    const Vec3 d = x[i] - x0_[i];
    const Vec2 r = d.head<2>() - b - x0_[i].z() * a;
    return r.squaredNorm() + d.z() * d.z();
  });
  // Plate grains: residuals are linear in z, so extreme at the plate's z extent.
  if (nb > 0)
    for (double z : {bottom_zmin_, bottom_zmax_}) r2 = std::max(r2, (b + z * a).squaredNorm());
  if (nt > 0)
    for (double z : {top_zmin_, top_zmax_}) r2 = std::max(r2, (dp - b - z * a).squaredNorm());
  const double R = std::sqrt(r2);
  return a.norm() * (range0_ + growth + 2 * R) + 2 * R + growth > skin;
}

}  // namespace jamfarm
