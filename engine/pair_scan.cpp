#include "engine/pair_scan.hpp"

#include <type_traits>

#include "engine/cpu_features.hpp"
#include "engine/neighbor_list.hpp"

#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace jamfarm {

static_assert(sizeof(Vec3) == 3 * sizeof(double), "positions are read as packed triples of doubles");

namespace {

// A list pair that does not touch: if it had a contact, the contact opened.
inline void erase_if_opened(const PairScan& s, std::uint32_t q) {
  if (s.state[q]) {
    s.state[q] = 0;
    if (s.u_t) s.u_t[q].setZero();
  }
}

// One pair, scalar: the reference the vector path reproduces operation by
// operation. Appends unconditionally and keeps the pair only if it touches:
// no branch, as a third to a half of the scanned pairs touch, unpredictably.
inline void scan_one(const PairScan& s, std::uint32_t k, ContactBatch& b, int& c) {
  const PrunedPairs* const p = s.pruned;
  const std::uint32_t i = p ? p->owner[k] : s.owner[k];
  const std::uint32_t partner = p ? p->partner[k] : s.partner[k];
  const std::uint32_t j = partner & NeighborList::kIndexMask;
  const Vec3 shift = p ? Vec3(p->sx[k], p->sy[k], p->sz[k]) : s.shift[partner >> NeighborList::kImageShift];
  const Vec3 d = s.x[i] - s.x[j] + shift;
  const double ri = p ? p->ri[k] : s.radius[i], rj = p ? p->rj[k] : s.radius[j];
  const double rsum = ri + rj;
  const std::uint32_t q = p ? p->slot[k] : k;
  const bool touches = d.squaredNorm() < rsum * rsum;
  b.i[c] = i;
  b.j[c] = j;
  b.k[c] = q;
  b.dx[c] = d.x();
  b.dy[c] = d.y();
  b.dz[c] = d.z();
  b.ri[c] = ri;
  b.rj[c] = rj;
  if (p) b.m_eff[c] = p->m_eff[k];
  c += touches;
  if (!touches) erase_if_opened(s, q);
}

std::uint32_t scan_scalar(const PairScan& s, std::uint32_t k, std::uint32_t end, ContactBatch& b) {
  int c = b.size;  // in a register: stores through the uint32 and byte arrays may alias an int
  for (; k < end && c <= ContactBatch::kCapacity - kScanReserve; ++k) scan_one(s, k, b, c);
  b.size = c;
  return k;
}

// Every array of the pruned list to n pairs: room for every listed pair
// before a prune, the pairs kept after it.
void resize_pruned(std::size_t n, PrunedPairs& out) {
  for (auto* v : {&out.owner, &out.partner, &out.slot}) v->resize(n);
  for (auto* v : {&out.sx, &out.sy, &out.sz, &out.ri, &out.rj, &out.m_eff}) v->resize(n);
}

// Pairs k..end-1 of the list: keeps those closer than cutoff, with the data
// each step would otherwise gather (the same operations as the scan's).
void prune_scalar(const PairScan& s, std::uint32_t k, std::uint32_t end, double cutoff, PrunedPairs& out,
                  std::size_t& n) {
  const double cut2 = cutoff * cutoff;
  for (; k < end; ++k) {
    const std::uint32_t i = s.owner[k], j = s.partner[k] & NeighborList::kIndexMask;
    const Vec3& shift = s.shift[s.partner[k] >> NeighborList::kImageShift];
    if ((s.x[i] - s.x[j] + shift).squaredNorm() < cut2) {
      out.owner[n] = i;
      out.partner[n] = s.partner[k];
      out.slot[n] = k;
      out.sx[n] = shift.x();
      out.sy[n] = shift.y();
      out.sz[n] = shift.z();
      out.ri[n] = s.radius[i];
      out.rj[n] = s.radius[j];
      out.m_eff[n] = 1.0 / (s.inv_contact_mass[i] + s.inv_contact_mass[j]);
      ++n;
    } else {
      erase_if_opened(s, k);
    }
  }
}

void gather_portable(ContactBatch& b, const Vec3* v, const Vec3* omega, const double* inv_m, const Vec3* u_t) {
  for (int c = 0; c < b.size; ++c) {
    const std::uint32_t i = b.i[c], j = b.j[c];
    const Vec3 dv = v[i] - v[j];
    b.vx[c] = dv.x();
    b.vy[c] = dv.y();
    b.vz[c] = dv.z();
    if (inv_m) b.m_eff[c] = 1.0 / (inv_m[i] + inv_m[j]);
    if (u_t) {
      const Vec3 w = b.ri[c] * omega[i] + b.rj[c] * omega[j];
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

// Bit b set where byte b of w is not zero: the high bit of each nonzero
// byte, then the eight collected into the top byte by one multiply.
inline unsigned nonzero_bytes(std::uint64_t w) {
  const std::uint64_t low7 = 0x7f7f7f7f7f7f7f7full;
  const std::uint64_t high = (((w & low7) + low7) | w) & ~low7;
  return static_cast<unsigned>(((high >> 7) * 0x0102040810204080ull) >> 56);
}

#if defined(__x86_64__)
// A full gather into zeros (the unmasked intrinsic trips GCC 12's
// maybe-uninitialized warning on its undefined source operand).
__attribute__((target("avx512f"))) inline __m512d gather(__m256i index, const double* base) {
  return _mm512_mask_i32gather_pd(_mm512_setzero_pd(), 0xff, index, base, 8);
}

__attribute__((target("avx512f,avx512vl"))) inline __m256i times3(__m256i i) {
  return _mm256_add_epi32(i, _mm256_slli_epi32(i, 1));
}


// |d|^2 = (dx dx + dy dy) + dz dz, as Eigen's squaredNorm sums it.
__attribute__((target("avx512f"))) inline __m512d squared_norm(__m512d dx, __m512d dy, __m512d dz) {
  return _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dy, dy)), _mm512_mul_pd(dz, dz));
}

// Eight lanes of a particle's three components: d[0] x, d[1] y, d[2] z.
struct Triple {
  __m512d d[3];
};

// The three components of the particles idx[0..7] & mask, each particle's
// triple loaded as one 32-byte row (the fourth double masked off, so the
// last particle's row stays inside the array) and the eight rows transposed:
// the same doubles as three gathers, from eight loads instead of twenty-four.
// Four unpacks within 128-bit lanes and three two-source permutes. (The
// masked forms with a full mask: the plain ones trip GCC 12's
// maybe-uninitialized warning, as the gathers do.)
__attribute__((target("avx512f,avx512vl"))) inline Triple rows_transposed(const std::uint32_t* idx,
                                                                            std::uint32_t mask, const double* base) {
  __m512d two[4];  // [x y z 0 | x y z 0] of lanes 2p and 2p + 1
  for (int p = 0; p < 4; ++p) {
    const __m512d lo = _mm512_maskz_loadu_pd(0x7, base + 3 * std::size_t{idx[2 * p] & mask});
    const __m256d hi = _mm256_maskz_loadu_pd(0x7, base + 3 * std::size_t{idx[2 * p + 1] & mask});
    two[p] = _mm512_mask_insertf64x4(lo, 0xff, lo, hi, 1);
  }
  // Within 128-bit lanes: [x0 x2 | z0 z2 | x1 x3 | z1 z3] and [y0 y2 | 0 0 | y1 y3 | 0 0], likewise for 4 - 7.
  const __m512d xz_lo = _mm512_mask_unpacklo_pd(two[0], 0xff, two[0], two[1]);
  const __m512d y_lo = _mm512_mask_unpackhi_pd(two[0], 0xff, two[0], two[1]);
  const __m512d xz_hi = _mm512_mask_unpacklo_pd(two[2], 0xff, two[2], two[3]);
  const __m512d y_hi = _mm512_mask_unpackhi_pd(two[2], 0xff, two[2], two[3]);
  const __m512i first = _mm512_setr_epi64(0, 4, 1, 5, 8, 12, 9, 13), second = _mm512_setr_epi64(2, 6, 3, 7, 10, 14, 11, 15);
  Triple t;
  t.d[0] = _mm512_permutex2var_pd(xz_lo, first, xz_hi);
  t.d[1] = _mm512_permutex2var_pd(y_lo, first, y_hi);
  t.d[2] = _mm512_permutex2var_pd(xz_lo, second, xz_hi);
  return t;
}

// One particle's three components (x, y, z: component d at base[3 i + d])
// for the eight lanes i = vi = idx[0..7]. When every lane's i lies within the
// five particles from lane 0's (a pair list or batch grouped by owner mostly
// does), two loads of the sixteen doubles from 3 i_0 and a two-source
// permute per component; else rows_transposed. `size`: particles in the
// array (the loads stay inside it).
__attribute__((target("avx512f,avx512vl"))) inline Triple owner_components(__m256i vi, const std::uint32_t* idx,
                                                                             const double* base, std::size_t size) {
  const std::uint32_t first = static_cast<std::uint32_t>(_mm256_cvtsi256_si32(vi));
  const __m256i rel = _mm256_sub_epi32(vi, _mm256_set1_epi32(static_cast<int>(first)));
  Triple t;
  if (_mm256_cmple_epu32_mask(rel, _mm256_set1_epi32(4)) == 0xff && 3 * std::size_t{first} + 16 <= 3 * size) {
    const double* const w = base + 3 * std::size_t{first};
    const __m512d lo = _mm512_loadu_pd(w), hi = _mm512_loadu_pd(w + 8);
    const __m512i rel3 = _mm512_maskz_cvtepu32_epi64(0xff, times3(rel));
    for (int d = 0; d < 3; ++d)
      t.d[d] = _mm512_permutex2var_pd(lo, _mm512_add_epi64(rel3, _mm512_set1_epi64(d)), hi);
  } else {
    t = rows_transposed(idx, ~0u, base);
  }
  return t;
}

// r_ij = (x_i - x_j) + shift of the eight pairs k..k+7 of an owner and a
// partner array, as Eigen evaluates it: the owners as a window (or rows),
// the partners as rows.
__attribute__((target("avx512f,avx512vl"))) inline Triple separations(__m256i vi, const std::uint32_t* owner,
                                                                        const std::uint32_t* partner,
                                                                        const double* x, std::size_t size,
                                                                        const Triple& shift) {
  const Triple xi = owner_components(vi, owner, x, size);
  const Triple xj = rows_transposed(partner, NeighborList::kIndexMask, x);
  Triple d;
  for (int c = 0; c < 3; ++c) d.d[c] = _mm512_add_pd(_mm512_sub_pd(xi.d[c], xj.d[c]), shift.d[c]);
  return d;
}

// The image shifts of eight pairs from the partners' image codes
// (sx + 1) + 3 (sy + 1) + 9 (sz + 1): each component takes one of three
// values, -l, 0 or l, which shift[0], shift[13] and shift[26] hold, so the
// code's digits pick it by a permute (cheaper than gathering 24 doubles).
// The digits by multiply and shift: c / 9 = (57 c) >> 9 for c < 27, and
// r / 3 = (11 r) >> 5 for r < 9.
__attribute__((target("avx512f,avx512vl"))) inline Triple image_shifts(__m256i partner, const double* shift) {
  const __m256i code = _mm256_srli_epi32(partner, NeighborList::kImageShift);
  const __m256i zd = _mm256_srli_epi32(_mm256_mullo_epi32(code, _mm256_set1_epi32(57)), 9);
  const __m256i rem = _mm256_sub_epi32(code, _mm256_mullo_epi32(zd, _mm256_set1_epi32(9)));
  const __m256i yd = _mm256_srli_epi32(_mm256_mullo_epi32(rem, _mm256_set1_epi32(11)), 5);
  const __m256i xd = _mm256_sub_epi32(rem, _mm256_mullo_epi32(yd, _mm256_set1_epi32(3)));
  Triple t;
  const __m256i digit[3] = {xd, yd, zd};
  for (int d = 0; d < 3; ++d) {
    const __m512d values = _mm512_setr_pd(shift[d], shift[3 * 13 + d], shift[3 * 26 + d], 0, 0, 0, 0, 0);
    t.d[d] = _mm512_maskz_permutexvar_pd(0xff, _mm512_maskz_cvtepu32_epi64(0xff, digit[d]), values);
  }
  return t;
}

// base[i] for the eight lanes' i = idx: when every lane lies within the
// eight values from lane 0's (the owners of a list's consecutive pairs mostly
// do), one load and a permute; else a gather.
__attribute__((target("avx512f,avx512vl"))) inline __m512d owner_values(__m256i vi, const double* base,
                                                                          std::size_t size) {
  const std::uint32_t first = static_cast<std::uint32_t>(_mm256_cvtsi256_si32(vi));
  const __m256i rel = _mm256_sub_epi32(vi, _mm256_set1_epi32(static_cast<int>(first)));
  if (_mm256_cmple_epu32_mask(rel, _mm256_set1_epi32(7)) == 0xff && std::size_t{first} + 8 <= size)
    return _mm512_maskz_permutexvar_pd(0xff, _mm512_maskz_cvtepu32_epi64(0xff, rel), _mm512_loadu_pd(base + first));
  return gather(vi, base);
}

template <bool Pruned>
__attribute__((target("avx512f,avx512vl"))) std::uint32_t scan_avx512(const PairScan& s, std::uint32_t k,
                                                                       std::uint32_t end, ContactBatch& b) {
  const double* const x = s.x[0].data();
  const double* const sh = s.shift[0].data();
  // The pruned list's arrays as locals: the compressed stores below may alias
  // anything, and would otherwise reload each pointer at every eight pairs.
  const PrunedPairs* const p = s.pruned;
  const std::uint32_t* const owner = Pruned ? p->owner.data() : s.owner;
  const std::uint32_t* const partner = Pruned ? p->partner.data() : s.partner;
  const std::uint32_t* const slot = Pruned ? p->slot.data() : nullptr;
  const double* const sx = Pruned ? p->sx.data() : nullptr;
  const double* const sy = Pruned ? p->sy.data() : nullptr;
  const double* const sz = Pruned ? p->sz.data() : nullptr;
  const double* const pri = Pruned ? p->ri.data() : nullptr;
  const double* const prj = Pruned ? p->rj.data() : nullptr;
  const double* const pm_eff = Pruned ? p->m_eff.data() : nullptr;
  const __m256i index_mask = _mm256_set1_epi32(static_cast<int>(NeighborList::kIndexMask));
  const __m256i lane = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
  int c = b.size;
  for (; k + 8 <= end && c <= ContactBatch::kCapacity - kScanReserve; k += 8) {
    const __m256i vi = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(owner + k));
    const __m256i pj = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(partner + k));
    const __m256i vj = _mm256_and_si256(pj, index_mask);
    // d = (x_i - x_j) + shift, as Eigen evaluates it; the shift, the radii and
    // m_eff stored by the prune, else gathered.
    const Triple shift = Pruned ? Triple{{_mm512_loadu_pd(sx + k), _mm512_loadu_pd(sy + k), _mm512_loadu_pd(sz + k)}}
                                : image_shifts(pj, sh);
    const Triple d = separations(vi, owner + k, partner + k, x, s.size, shift);
    const __m512d dx = d.d[0], dy = d.d[1], dz = d.d[2];
    const __m512d ri = Pruned ? _mm512_loadu_pd(pri + k) : gather(vi, s.radius);
    const __m512d rj = Pruned ? _mm512_loadu_pd(prj + k) : gather(vj, s.radius);
    const __m512d rsum = _mm512_add_pd(ri, rj);
    const __mmask8 touch = _mm512_cmp_pd_mask(squared_norm(dx, dy, dz), _mm512_mul_pd(rsum, rsum), _CMP_LT_OQ);
    const __m256i q = Pruned ? _mm256_loadu_si256(reinterpret_cast<const __m256i*>(slot + k))
                             : _mm256_add_epi32(_mm256_set1_epi32(static_cast<int>(k)), lane);
    _mm256_mask_compressstoreu_epi32(b.i + c, touch, vi);
    _mm256_mask_compressstoreu_epi32(b.j + c, touch, vj);
    _mm256_mask_compressstoreu_epi32(b.k + c, touch, q);
    _mm512_mask_compressstoreu_pd(b.dx + c, touch, dx);
    _mm512_mask_compressstoreu_pd(b.dy + c, touch, dy);
    _mm512_mask_compressstoreu_pd(b.dz + c, touch, dz);
    _mm512_mask_compressstoreu_pd(b.ri + c, touch, ri);
    _mm512_mask_compressstoreu_pd(b.rj + c, touch, rj);
    if constexpr (Pruned) _mm512_mask_compressstoreu_pd(b.m_eff + c, touch, _mm512_loadu_pd(pm_eff + k));
    c += __builtin_popcount(touch);
    // Contacts that opened (had a state, no longer touch): rare, scalar.
    const unsigned apart = static_cast<unsigned>(~touch) & 0xffu;
    if constexpr (Pruned) {
      // Which of the eight had a state, read without a branch: a loop over
      // the untouched lanes alone has a trip count that varies at random
      // (0 - 8), and its mispredicted exit cost more than the eight loads.
      unsigned had = 0;
      for (int l = 0; l < 8; ++l) had |= static_cast<unsigned>(s.state[slot[k + l]] != 0) << l;
      for (unsigned m = apart & had; m; m &= m - 1) erase_if_opened(s, slot[k + static_cast<std::uint32_t>(__builtin_ctz(m))]);
    } else {
      std::uint64_t st;
      __builtin_memcpy(&st, s.state + k, 8);
      for (unsigned m = apart & nonzero_bytes(st); m; m &= m - 1)
        erase_if_opened(s, k + static_cast<std::uint32_t>(__builtin_ctz(m)));
    }
  }
  b.size = c;
  return scan_scalar(s, k, end, b);  // the tail (fewer than 8 pairs), or nothing if the batch is full
}

__attribute__((target("avx512f,avx512vl"))) void prune_avx512(const PairScan& s, std::uint32_t end, double cutoff,
                                                               PrunedPairs& out, std::size_t& n) {
  const double* const x = s.x[0].data();
  const double* const sh = s.shift[0].data();
  const __m256i index_mask = _mm256_set1_epi32(static_cast<int>(NeighborList::kIndexMask));
  const __m256i lane = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
  const __m512d cut2 = _mm512_set1_pd(cutoff * cutoff), one = _mm512_set1_pd(1.0);
  std::uint32_t k = 0;
  for (; k + 8 <= end; k += 8) {
    const __m256i vi = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(s.owner + k));
    const __m256i pj = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(s.partner + k));
    const __m256i vj = _mm256_and_si256(pj, index_mask);
    const Triple shift = image_shifts(pj, sh);
    const Triple d = separations(vi, s.owner + k, s.partner + k, x, s.size, shift);
    const __m512d dx = d.d[0], dy = d.d[1], dz = d.d[2];
    const __mmask8 keep = _mm512_cmp_pd_mask(squared_norm(dx, dy, dz), cut2, _CMP_LT_OQ);
    const __m512d ri = owner_values(vi, s.radius, s.size), rj = gather(vj, s.radius);
    const __m512d inv_sum =
        _mm512_add_pd(owner_values(vi, s.inv_contact_mass, s.size), gather(vj, s.inv_contact_mass));
    _mm256_mask_compressstoreu_epi32(out.owner.data() + n, keep, vi);
    _mm256_mask_compressstoreu_epi32(out.partner.data() + n, keep, pj);
    _mm256_mask_compressstoreu_epi32(out.slot.data() + n, keep,
                                     _mm256_add_epi32(_mm256_set1_epi32(static_cast<int>(k)), lane));
    _mm512_mask_compressstoreu_pd(out.sx.data() + n, keep, shift.d[0]);
    _mm512_mask_compressstoreu_pd(out.sy.data() + n, keep, shift.d[1]);
    _mm512_mask_compressstoreu_pd(out.sz.data() + n, keep, shift.d[2]);
    _mm512_mask_compressstoreu_pd(out.ri.data() + n, keep, ri);
    _mm512_mask_compressstoreu_pd(out.rj.data() + n, keep, rj);
    _mm512_mask_compressstoreu_pd(out.m_eff.data() + n, keep, _mm512_div_pd(one, inv_sum));
    n += static_cast<std::size_t>(__builtin_popcount(keep));
    std::uint64_t st;
    __builtin_memcpy(&st, s.state + k, 8);
    for (unsigned m = static_cast<unsigned>(~keep) & nonzero_bytes(st) & 0xffu; m; m &= m - 1)
      erase_if_opened(s, k + static_cast<std::uint32_t>(__builtin_ctz(m)));
  }
  prune_scalar(s, k, end, cutoff, out, n);
}

__attribute__((target("avx512f,avx512vl"))) inline __m512d gather_masked(__mmask8 m, __m256i index,
                                                                            const double* base) {
  return _mm512_mask_i32gather_pd(_mm512_setzero_pd(), m, index, base, 8);
}

// The three components of base[i] for the lanes of m (i3 = 3 i): the
// batch's last, partial group of eight.
__attribute__((target("avx512f,avx512vl"))) inline Triple gathered_components(__mmask8 m, __m256i i3,
                                                                                const double* base) {
  Triple t;
  for (int d = 0; d < 3; ++d) t.d[d] = gather_masked(m, i3, base + d);
  return t;
}

// The owners' components: owner_components for a full group of eight.
__attribute__((target("avx512f,avx512vl"))) inline Triple owner_components_masked(__mmask8 m, __m256i vi,
                                                                                    const std::uint32_t* idx,
                                                                                    const double* base,
                                                                                    std::size_t size) {
  return m == 0xff ? owner_components(vi, idx, base, size) : gathered_components(m, times3(vi), base);
}

// A partner's (or a spring's, idx3 = 3 idx): rows_transposed for a full group.
__attribute__((target("avx512f,avx512vl"))) inline Triple partner_components_masked(__mmask8 m,
                                                                                      const std::uint32_t* idx,
                                                                                      __m256i idx3, const double* base) {
  return m == 0xff ? rows_transposed(idx, ~0u, base) : gathered_components(m, idx3, base);
}

__attribute__((target("avx512f,avx512vl"))) void gather_avx512(ContactBatch& b, const Vec3* v, const Vec3* omega,
                                                                const double* inv_m, const Vec3* u_t,
                                                                std::size_t size) {
  const double* const vb = v[0].data();
  const double* const wb = omega[0].data();
  const double* const ub = u_t ? u_t[0].data() : nullptr;
  for (int c = 0; c < b.size; c += 8) {
    const __mmask8 m = static_cast<__mmask8>(b.size - c >= 8 ? 0xff : (1u << (b.size - c)) - 1);
    const __m256i vi = _mm256_maskz_loadu_epi32(m, b.i + c);
    const __m256i vj = _mm256_maskz_loadu_epi32(m, b.j + c);
    const __m256i j3 = times3(vj);
    const Triple v_i = owner_components_masked(m, vi, b.i + c, vb, size);
    const Triple v_j = partner_components_masked(m, b.j + c, j3, vb);
    for (int d = 0; d < 3; ++d) {
      double* const out = d == 0 ? b.vx : d == 1 ? b.vy : b.vz;
      _mm512_mask_storeu_pd(out + c, m, _mm512_sub_pd(v_i.d[d], v_j.d[d]));
    }
    if (inv_m) {
      const __m512d inv_sum = _mm512_add_pd(gather_masked(m, vi, inv_m), gather_masked(m, vj, inv_m));
      // Lanes past the end hold 0 + 0: divide by one there instead of zero.
      _mm512_mask_storeu_pd(b.m_eff + c, m,
                            _mm512_div_pd(_mm512_set1_pd(1.0), _mm512_mask_blend_pd(m, _mm512_set1_pd(1.0), inv_sum)));
    }
    if (ub) {
      const __m512d ri = _mm512_maskz_loadu_pd(m, b.ri + c), rj = _mm512_maskz_loadu_pd(m, b.rj + c);
      const __m256i k3 = times3(_mm256_maskz_loadu_epi32(m, b.k + c));
      const Triple w_i = owner_components_masked(m, vi, b.i + c, wb, size);
      const Triple w_j = partner_components_masked(m, b.j + c, j3, wb);
      const Triple u = partner_components_masked(m, b.k + c, k3, ub);
      for (int d = 0; d < 3; ++d) {
        double* const wout = d == 0 ? b.wx : d == 1 ? b.wy : b.wz;
        double* const uout = d == 0 ? b.ux : d == 1 ? b.uy : b.uz;
        _mm512_mask_storeu_pd(wout + c, m, _mm512_add_pd(_mm512_mul_pd(ri, w_i.d[d]), _mm512_mul_pd(rj, w_j.d[d])));
        _mm512_mask_storeu_pd(uout + c, m, u.d[d]);
      }
    }
  }
}

#endif

}  // namespace

void gather_kinematics_portable(ContactBatch& b, const Vec3* v, const Vec3* omega, const double* inv_contact_mass,
                                const Vec3* u_t) {
  gather_portable(b, v, omega, inv_contact_mass, u_t);
}

void gather_kinematics(ContactBatch& b, const Vec3* v, const Vec3* omega, const double* inv_contact_mass,
                       const Vec3* u_t, std::size_t size) {
#if defined(__x86_64__)
  static const bool avx512 = cpu_has_avx512();
  if (avx512) return gather_avx512(b, v, omega, inv_contact_mass, u_t, size);
#endif
  gather_portable(b, v, omega, inv_contact_mass, u_t);
}

std::uint32_t scan_pairs_portable(const PairScan& s, std::uint32_t k, std::uint32_t end, ContactBatch& b) {
  return scan_scalar(s, k, end, b);
}

std::uint32_t scan_pairs(const PairScan& s, std::uint32_t k, std::uint32_t end, ContactBatch& b) {
#if defined(__x86_64__)
  static const bool avx512 = cpu_has_avx512();
  if (avx512) return s.pruned ? scan_avx512<true>(s, k, end, b) : scan_avx512<false>(s, k, end, b);
#endif
  return scan_scalar(s, k, end, b);
}

void prune_pairs_portable(const PairScan& s, std::uint32_t end, double cutoff, PrunedPairs& out) {
  std::size_t n = 0;
  resize_pruned(end, out);
  prune_scalar(s, 0, end, cutoff, out, n);
  resize_pruned(n, out);
}

void prune_pairs(const PairScan& s, std::uint32_t end, double cutoff, PrunedPairs& out) {
#if defined(__x86_64__)
  static const bool avx512 = cpu_has_avx512();
  if (avx512) {
    std::size_t n = 0;
    resize_pruned(end, out);
    prune_avx512(s, end, cutoff, out, n);
    return resize_pruned(n, out);
  }
#endif
  prune_pairs_portable(s, end, cutoff, out);
}

}  // namespace jamfarm
