#include "engine/list_validity.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "engine/cpu_features.hpp"
#include "engine/max_chains.hpp"

#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace jamfarm {

namespace {

// |r_i|^2 = |(Delta_i)_xy - b - z0_i a|^2 + (Delta_i)_z^2 for grain i.
inline double residual2(const Vec3& x, const Vec3& x0, const Vec2& a, const Vec2& b) {
  const Vec3 d = x - x0;
  const Vec2 r = d.head<2>() - b - x0.z() * a;
  return r.squaredNorm() + d.z() * d.z();
}

double max_residual2_portable(const Vec3* x, const Vec3* x0, std::size_t n, const Vec2& a, const Vec2& b) {
  return max_over(n, [&](std::size_t i) { return residual2(x[i], x0[i], a, b); });
}

#if defined(__x86_64__)
// The components of eight packed triples (24 doubles in three registers):
// component c of triple l is double D = 3 l + c, taken from v0 and v1 when
// D < 16, else from v1 and v2 (two-source permutes, then a blend).
__attribute__((target("avx512f"))) inline __m512d component(__m512d v0, __m512d v1, __m512d v2, int c) {
  alignas(64) long long low[8], high[8];
  unsigned from_high = 0;
  for (int l = 0; l < 8; ++l) {
    const int d = 3 * l + c;
    low[l] = d < 16 ? d : 0;
    high[l] = d >= 16 ? d - 8 : 0;
    from_high |= static_cast<unsigned>(d >= 16) << l;
  }
  const __m512d first = _mm512_permutex2var_pd(v0, _mm512_load_si512(low), v1);
  const __m512d second = _mm512_permutex2var_pd(v1, _mm512_load_si512(high), v2);
  return _mm512_mask_blend_pd(static_cast<__mmask8>(from_high), first, second);
}

// Eight grains at a time, the same operations per grain as residual2; the
// maximum is exact in any order (a NaN, caught elsewhere, is skipped).
__attribute__((target("avx512f"))) double max_residual2_avx512(const Vec3* x, const Vec3* x0, std::size_t n,
                                                                const Vec2& a, const Vec2& b) {
  const double* const xs = x[0].data();
  const double* const x0s = x0[0].data();
  const __m512d ax = _mm512_set1_pd(a.x()), ay = _mm512_set1_pd(a.y());
  const __m512d bx = _mm512_set1_pd(b.x()), by = _mm512_set1_pd(b.y());
  __m512d m = _mm512_setzero_pd();
  std::size_t i = 0;
  for (; i + 8 <= n; i += 8) {
    const double* const p = xs + 3 * i;
    const double* const p0 = x0s + 3 * i;
    const __m512d r0 = _mm512_loadu_pd(p0), r1 = _mm512_loadu_pd(p0 + 8), r2 = _mm512_loadu_pd(p0 + 16);
    const __m512d d0 = _mm512_sub_pd(_mm512_loadu_pd(p), r0), d1 = _mm512_sub_pd(_mm512_loadu_pd(p + 8), r1),
                  d2 = _mm512_sub_pd(_mm512_loadu_pd(p + 16), r2);
    const __m512d z0 = component(r0, r1, r2, 2);
    const __m512d rx = _mm512_sub_pd(_mm512_sub_pd(component(d0, d1, d2, 0), bx), _mm512_mul_pd(z0, ax));
    const __m512d ry = _mm512_sub_pd(_mm512_sub_pd(component(d0, d1, d2, 1), by), _mm512_mul_pd(z0, ay));
    const __m512d dz = component(d0, d1, d2, 2);
    const __m512d v = _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(rx, rx), _mm512_mul_pd(ry, ry)), _mm512_mul_pd(dz, dz));
    m = _mm512_mask_max_pd(m, 0xff, v, m);  // a NaN v gives m (the second operand)
  }
  alignas(64) double lanes[8];
  _mm512_store_pd(lanes, m);
  double r = 0;
  for (double v : lanes) r = std::max(r, v);
  for (; i < n; ++i) r = std::max(r, residual2(x[i], x0[i], a, b));
  return r;
}
#endif

}  // namespace

double max_residual2(const Vec3* x, const Vec3* x0, std::size_t n, const Vec2& a, const Vec2& b) {
#if defined(__x86_64__)
  static const bool avx512 = cpu_has_avx512();
  if (avx512) return max_residual2_avx512(x, x0, n, a, b);
#endif
  return max_residual2_portable(x, x0, n, a, b);
}

double max_residual2_reference(const Vec3* x, const Vec3* x0, std::size_t n, const Vec2& a, const Vec2& b) {
  return max_residual2_portable(x, x0, n, a, b);
}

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
  double r2 = max_residual2(x.data(), x0_.data(), n_, a, b);
  // Plate grains: residuals are linear in z, so extreme at the plate's z extent.
  if (nb > 0)
    for (double z : {bottom_zmin_, bottom_zmax_}) r2 = std::max(r2, (b + z * a).squaredNorm());
  if (nt > 0)
    for (double z : {top_zmin_, top_zmax_}) r2 = std::max(r2, (dp - b - z * a).squaredNorm());
  const double R = std::sqrt(r2);
  return a.norm() * (range0_ + growth + 2 * R) + 2 * R + growth > skin;
}

}  // namespace jamfarm
