#include "engine/pair_scan.hpp"

#include <type_traits>

#include "engine/neighbor_list.hpp"

#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace jamfarm {

static_assert(sizeof(Vec3) == 3 * sizeof(double), "positions are read as packed triples of doubles");

namespace {

// The separation d = x_i - x_j + shift of scanned pair k and R_i + R_j.
inline void separation(const PairScan& s, std::uint32_t k, std::uint32_t& i, std::uint32_t& j, Vec3& d,
                       double& rsum) {
  i = s.owner[k];
  j = s.partner[k] & NeighborList::kIndexMask;
  d = s.x[i] - s.x[j] + s.shift[s.partner[k] >> NeighborList::kImageShift];
  rsum = s.radius[i] + s.radius[j];
}

// A list pair that does not touch: if it had a contact, the contact opened.
inline void erase_if_opened(const PairScan& s, std::uint32_t q) {
  if (s.state[q]) {
    s.state[q] = 0;
    if (s.u_t) s.u_t[q].setZero();
  }
}

// One pair, scalar: the reference the vector path reproduces operation by operation.
inline void scan_one(const PairScan& s, std::uint32_t k, ContactBatch& b, int& c) {
  std::uint32_t i, j;
  Vec3 d;
  double rsum;
  separation(s, k, i, j, d, rsum);
  const std::uint32_t q = s.slot ? s.slot[k] : k;
  const bool touches = d.squaredNorm() < rsum * rsum;
  // Append unconditionally and keep it only if the pair touches: no branch,
  // as a third of the listed pairs touch, unpredictably.
  b.i[c] = i;
  b.j[c] = j;
  b.k[c] = q;
  b.dx[c] = d.x();
  b.dy[c] = d.y();
  b.dz[c] = d.z();
  b.rsum[c] = rsum;
  c += touches;
  if (!touches) erase_if_opened(s, q);
}

std::uint32_t scan_scalar(const PairScan& s, std::uint32_t k, std::uint32_t end, ContactBatch& b) {
  int c = b.size;  // in a register: stores through the uint32 and byte arrays may alias an int
  for (; k < end && c <= ContactBatch::kCapacity - kScanReserve; ++k) scan_one(s, k, b, c);
  b.size = c;
  return k;
}

void prune_scalar(const PairScan& s, std::uint32_t k, std::uint32_t end, double cutoff, PrunedPairs& out,
                  std::size_t& n) {
  const double cut2 = cutoff * cutoff;
  for (; k < end; ++k) {
    std::uint32_t i, j;
    Vec3 d;
    double rsum;
    separation(s, k, i, j, d, rsum);
    if (d.squaredNorm() < cut2) {
      out.owner[n] = s.owner[k];
      out.partner[n] = s.partner[k];
      out.slot[n] = k;
      ++n;
    } else {
      erase_if_opened(s, k);
    }
  }
}

void gather_portable(ContactBatch& b, const Vec3* v, const Vec3* omega, const double* radius, const double* inv_m,
                     const Vec3* u_t) {
  for (int c = 0; c < b.size; ++c) {
    const std::uint32_t i = b.i[c], j = b.j[c];
    const Vec3 dv = v[i] - v[j];
    b.vx[c] = dv.x();
    b.vy[c] = dv.y();
    b.vz[c] = dv.z();
    b.m_eff[c] = 1.0 / (inv_m[i] + inv_m[j]);
    if (u_t) {
      const Vec3 w = radius[i] * omega[i] + radius[j] * omega[j];
      b.wx[c] = w.x();
      b.wy[c] = w.y();
      b.wz[c] = w.z();
      const Vec3& u = u_t[b.k[c]];
      b.ux[c] = u.x();
      b.uy[c] = u.y();
      b.uz[c] = u.z();
    }
  }
}

#if defined(__x86_64__)
// A full gather into zeros (the unmasked intrinsic trips GCC 12's
// maybe-uninitialized warning on its undefined source operand).
__attribute__((target("avx512f"))) inline __m512d gather(__m256i index, const double* base) {
  return _mm512_mask_i32gather_pd(_mm512_setzero_pd(), 0xff, index, base, 8);
}

// The separations of the eight pairs from k on: d (as Eigen evaluates
// (x_i - x_j) + shift) and R_i + R_j.
struct Separations {
  __m256i i, j;
  __m512d dx, dy, dz, rsum, d2;
};

__attribute__((target("avx512f,avx512vl"))) inline Separations separations8(const PairScan& s, std::uint32_t k) {
  const double* const x = s.x[0].data();
  const double* const sh = s.shift[0].data();
  Separations r;
  r.i = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(s.owner + k));
  const __m256i p = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(s.partner + k));
  r.j = _mm256_and_si256(p, _mm256_set1_epi32(static_cast<int>(NeighborList::kIndexMask)));
  const __m256i img = _mm256_srli_epi32(p, NeighborList::kImageShift);
  const __m256i i3 = _mm256_add_epi32(r.i, _mm256_slli_epi32(r.i, 1));
  const __m256i j3 = _mm256_add_epi32(r.j, _mm256_slli_epi32(r.j, 1));
  const __m256i s3 = _mm256_add_epi32(img, _mm256_slli_epi32(img, 1));
  r.dx = _mm512_add_pd(_mm512_sub_pd(gather(i3, x), gather(j3, x)), gather(s3, sh));
  r.dy = _mm512_add_pd(_mm512_sub_pd(gather(i3, x + 1), gather(j3, x + 1)), gather(s3, sh + 1));
  r.dz = _mm512_add_pd(_mm512_sub_pd(gather(i3, x + 2), gather(j3, x + 2)), gather(s3, sh + 2));
  r.rsum = _mm512_add_pd(gather(r.i, s.radius), gather(r.j, s.radius));
  // |d|^2 = (dx dx + dy dy) + dz dz, as Eigen's squaredNorm sums it.
  r.d2 = _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(r.dx, r.dx), _mm512_mul_pd(r.dy, r.dy)),
                       _mm512_mul_pd(r.dz, r.dz));
  return r;
}

template <bool Pruned>
__attribute__((target("avx512f,avx512vl"))) std::uint32_t scan_avx512(const PairScan& s, std::uint32_t k,
                                                                       std::uint32_t end, ContactBatch& b) {
  const __m256i lane = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
  int c = b.size;
  for (; k + 8 <= end && c <= ContactBatch::kCapacity - kScanReserve; k += 8) {
    const Separations p = separations8(s, k);
    const __mmask8 touch = _mm512_cmp_pd_mask(p.d2, _mm512_mul_pd(p.rsum, p.rsum), _CMP_LT_OQ);
    const __m256i q = Pruned ? _mm256_loadu_si256(reinterpret_cast<const __m256i*>(s.slot + k))
                             : _mm256_add_epi32(_mm256_set1_epi32(static_cast<int>(k)), lane);
    _mm256_mask_compressstoreu_epi32(b.i + c, touch, p.i);
    _mm256_mask_compressstoreu_epi32(b.j + c, touch, p.j);
    _mm256_mask_compressstoreu_epi32(b.k + c, touch, q);
    _mm512_mask_compressstoreu_pd(b.dx + c, touch, p.dx);
    _mm512_mask_compressstoreu_pd(b.dy + c, touch, p.dy);
    _mm512_mask_compressstoreu_pd(b.dz + c, touch, p.dz);
    _mm512_mask_compressstoreu_pd(b.rsum + c, touch, p.rsum);
    c += __builtin_popcount(touch);
    // Contacts that opened (had a state, no longer touch): rare, scalar.
    const unsigned apart = static_cast<unsigned>(~touch) & 0xffu;
    if constexpr (Pruned) {
      for (unsigned m = apart; m; m &= m - 1) erase_if_opened(s, s.slot[k + static_cast<std::uint32_t>(__builtin_ctz(m))]);
    } else {
      std::uint64_t st;
      __builtin_memcpy(&st, s.state + k, 8);
      if (st)
        for (unsigned m = apart; m; m &= m - 1) erase_if_opened(s, k + static_cast<std::uint32_t>(__builtin_ctz(m)));
    }
  }
  b.size = c;
  return scan_scalar(s, k, end, b);  // the tail (fewer than 8 pairs), or nothing if the batch is full
}

__attribute__((target("avx512f,avx512vl"))) void prune_avx512(const PairScan& s, std::uint32_t end, double cutoff,
                                                               PrunedPairs& out, std::size_t& n) {
  const __m256i lane = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
  const __m512d cut2 = _mm512_set1_pd(cutoff * cutoff);
  std::uint32_t k = 0;
  for (; k + 8 <= end; k += 8) {
    const Separations p = separations8(s, k);
    const __mmask8 keep = _mm512_cmp_pd_mask(p.d2, cut2, _CMP_LT_OQ);
    const __m256i partner = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(s.partner + k));
    _mm256_mask_compressstoreu_epi32(out.owner.data() + n, keep, p.i);
    _mm256_mask_compressstoreu_epi32(out.partner.data() + n, keep, partner);
    _mm256_mask_compressstoreu_epi32(out.slot.data() + n, keep,
                                     _mm256_add_epi32(_mm256_set1_epi32(static_cast<int>(k)), lane));
    n += static_cast<std::size_t>(__builtin_popcount(keep));
    std::uint64_t st;
    __builtin_memcpy(&st, s.state + k, 8);
    if (st)
      for (unsigned m = static_cast<unsigned>(~keep) & 0xffu; m; m &= m - 1)
        erase_if_opened(s, k + static_cast<std::uint32_t>(__builtin_ctz(m)));
  }
  prune_scalar(s, k, end, cutoff, out, n);
}

__attribute__((target("avx512f,avx512vl"))) inline __m512d gather_masked(__mmask8 m, __m256i index,
                                                                            const double* base) {
  return _mm512_mask_i32gather_pd(_mm512_setzero_pd(), m, index, base, 8);
}

__attribute__((target("avx512f,avx512vl"))) void gather_avx512(ContactBatch& b, const Vec3* v, const Vec3* omega,
                                                                const double* radius, const double* inv_m,
                                                                const Vec3* u_t) {
  const double* const vb = v[0].data();
  const double* const wb = omega[0].data();
  const double* const ub = u_t ? u_t[0].data() : nullptr;
  for (int c = 0; c < b.size; c += 8) {
    const __mmask8 m = static_cast<__mmask8>(b.size - c >= 8 ? 0xff : (1u << (b.size - c)) - 1);
    const __m256i vi = _mm256_maskz_loadu_epi32(m, b.i + c);
    const __m256i vj = _mm256_maskz_loadu_epi32(m, b.j + c);
    const __m256i i3 = _mm256_add_epi32(vi, _mm256_slli_epi32(vi, 1));
    const __m256i j3 = _mm256_add_epi32(vj, _mm256_slli_epi32(vj, 1));
    for (int d = 0; d < 3; ++d) {
      double* const out = d == 0 ? b.vx : d == 1 ? b.vy : b.vz;
      _mm512_mask_storeu_pd(out + c, m, _mm512_sub_pd(gather_masked(m, i3, vb + d), gather_masked(m, j3, vb + d)));
    }
    const __m512d inv_sum = _mm512_add_pd(gather_masked(m, vi, inv_m), gather_masked(m, vj, inv_m));
    // Lanes past the end hold 0 + 0: divide by one there instead of zero.
    _mm512_mask_storeu_pd(b.m_eff + c, m,
                          _mm512_div_pd(_mm512_set1_pd(1.0), _mm512_mask_blend_pd(m, _mm512_set1_pd(1.0), inv_sum)));
    if (ub) {
      const __m512d ri = gather_masked(m, vi, radius), rj = gather_masked(m, vj, radius);
      const __m256i vk = _mm256_maskz_loadu_epi32(m, b.k + c);
      const __m256i k3 = _mm256_add_epi32(vk, _mm256_slli_epi32(vk, 1));
      for (int d = 0; d < 3; ++d) {
        double* const wout = d == 0 ? b.wx : d == 1 ? b.wy : b.wz;
        double* const uout = d == 0 ? b.ux : d == 1 ? b.uy : b.uz;
        _mm512_mask_storeu_pd(wout + c, m,
                              _mm512_add_pd(_mm512_mul_pd(ri, gather_masked(m, i3, wb + d)),
                                            _mm512_mul_pd(rj, gather_masked(m, j3, wb + d))));
        _mm512_mask_storeu_pd(uout + c, m, gather_masked(m, k3, ub + d));
      }
    }
  }
}

bool cpu_has_avx512() {
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl");
}
#endif

}  // namespace

void gather_kinematics_portable(ContactBatch& b, const Vec3* v, const Vec3* omega, const double* radius,
                                const double* inv_contact_mass, const Vec3* u_t) {
  gather_portable(b, v, omega, radius, inv_contact_mass, u_t);
}

void gather_kinematics(ContactBatch& b, const Vec3* v, const Vec3* omega, const double* radius,
                       const double* inv_contact_mass, const Vec3* u_t) {
#if defined(__x86_64__)
  static const bool avx512 = cpu_has_avx512();
  if (avx512) return gather_avx512(b, v, omega, radius, inv_contact_mass, u_t);
#endif
  gather_portable(b, v, omega, radius, inv_contact_mass, u_t);
}

std::uint32_t scan_pairs_portable(const PairScan& s, std::uint32_t k, std::uint32_t end, ContactBatch& b) {
  return scan_scalar(s, k, end, b);
}

std::uint32_t scan_pairs(const PairScan& s, std::uint32_t k, std::uint32_t end, ContactBatch& b) {
#if defined(__x86_64__)
  static const bool avx512 = cpu_has_avx512();
  if (avx512) return s.slot ? scan_avx512<true>(s, k, end, b) : scan_avx512<false>(s, k, end, b);
#endif
  return scan_scalar(s, k, end, b);
}

namespace {
// Room for every pair; the size is set once the kept ones are known.
std::size_t prune_begin(std::uint32_t end, PrunedPairs& out) {
  out.owner.resize(end);
  out.partner.resize(end);
  out.slot.resize(end);
  return 0;
}
void prune_end(std::size_t n, PrunedPairs& out) {
  out.owner.resize(n);
  out.partner.resize(n);
  out.slot.resize(n);
}
}  // namespace

void prune_pairs_portable(const PairScan& s, std::uint32_t end, double cutoff, PrunedPairs& out) {
  std::size_t n = prune_begin(end, out);
  prune_scalar(s, 0, end, cutoff, out, n);
  prune_end(n, out);
}

void prune_pairs(const PairScan& s, std::uint32_t end, double cutoff, PrunedPairs& out) {
#if defined(__x86_64__)
  static const bool avx512 = cpu_has_avx512();
  if (avx512) {
    std::size_t n = prune_begin(end, out);
    prune_avx512(s, end, cutoff, out, n);
    return prune_end(n, out);
  }
#endif
  prune_pairs_portable(s, end, cutoff, out);
}

}  // namespace jamfarm
