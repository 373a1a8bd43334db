#include "engine/pair_search.hpp"

#include <algorithm>

#include "engine/cpu_features.hpp"
#include "engine/neighbor_list.hpp"

#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace jamfarm {

namespace {

// Room for `more` pairs after the `size` found.
void reserve_found(FoundPairs& out, std::size_t more) {
  if (out.size + more <= out.owner.size()) return;
  const std::size_t n = std::max(2 * out.owner.size(), out.size + more) + 1024;
  out.owner.resize(n);
  out.partner.resize(n);
}

// The candidates of particle a in the h-th cell of its half stencil: the
// later members of its own cell, or all of another's.
struct Candidates {
  const std::uint32_t* begin;
  const std::uint32_t* end;
};
inline Candidates candidates(const CellList& cells, const std::uint32_t* pa, int h, const CellList::Neighbor& nb) {
  return {h == 0 ? pa + 1 : cells.begin(nb.cell), cells.end(nb.cell)};
}

// The most candidates any particle of cell c has.
std::size_t most_candidates(const CellList& cells, const std::array<CellList::Neighbor, 14>& nb, int m) {
  std::size_t n = 0;
  for (int h = 0; h < m; ++h) n += static_cast<std::size_t>(cells.end(nb[h].cell) - cells.begin(nb[h].cell));
  return n;
}

void search_scalar(const CellList& cells, const std::vector<Vec3>& x, std::size_t n_mobile, double cutoff,
                   const std::array<Vec3, 27>& shift, FoundPairs& out) {
  const double cut2 = cutoff * cutoff;
  std::array<CellList::Neighbor, 14> nb;
  out.size = 0;
  const int ncell = cells.nx() * cells.ny() * cells.nz();
  for (int c = 0; c < ncell; ++c) {
    const int m = cells.half_neighbors(c, nb);
    reserve_found(out, static_cast<std::size_t>(cells.end(c) - cells.begin(c)) * most_candidates(cells, nb, m));
    std::uint32_t* const owner = out.owner.data();
    std::uint32_t* const partner = out.partner.data();
    std::size_t found = out.size;
    for (const std::uint32_t* pa = cells.begin(c); pa != cells.end(c); ++pa) {
      const std::uint32_t a = *pa;
      const Vec3 xa = x[a];
      const bool a_plate = a >= n_mobile;
      for (int h = 0; h < m; ++h) {
        const Vec3& s = shift[nb[h].image];
        const std::uint32_t image = static_cast<std::uint32_t>(nb[h].image) << NeighborList::kImageShift;
        const std::uint32_t mirror = static_cast<std::uint32_t>(26 - nb[h].image) << NeighborList::kImageShift;
        // Without a branch on the distance: each candidate is written and
        // kept only if it is in range (about a tenth are, unpredictably).
        const Candidates r = candidates(cells, pa, h, nb[h]);
        for (const std::uint32_t* pb = r.begin; pb != r.end; ++pb) {
          const std::uint32_t b = *pb;
          const bool b_plate = b >= n_mobile;
          const bool keep = !(a_plate && b_plate) && (xa - x[b] + s).squaredNorm() < cut2;
          // x_a - x_b + s is the separation; owned by b it is x_b - x_a - s.
          const bool a_owns = !a_plate && (b_plate || a < b);
          owner[found] = a_owns ? a : b;
          partner[found] = a_owns ? b | image : a | mirror;
          found += keep;
        }
      }
    }
    out.size = found;
  }
}

#if defined(__x86_64__)
// The same walk over cells and stencils as search_scalar, written out again:
// shared as a template taking the loop body, the body (a lambda of another
// target) was not inlined, and the search took ~1.3x as long.
__attribute__((target("avx512f,avx512vl"))) void search_avx512(const CellList& cells, const std::vector<Vec3>& x,
                                                                std::size_t n_mobile, double cutoff,
                                                                const std::array<Vec3, 27>& shift, FoundPairs& out) {
  // The positions in cell order: a cell's candidates are then contiguous.
  const std::uint32_t* const member = cells.begin(0);
  const std::size_t count = x.size();
  out.x.resize(count);
  out.y.resize(count);
  out.z.resize(count);
  for (std::size_t p = 0; p < count; ++p) {
    const Vec3& r = x[member[p]];
    out.x[p] = r.x();
    out.y[p] = r.y();
    out.z[p] = r.z();
  }
  const double* const cx = out.x.data();
  const double* const cy = out.y.data();
  const double* const cz = out.z.data();
  const __m512d cut2 = _mm512_set1_pd(cutoff * cutoff);
  const __m256i mobile = _mm256_set1_epi32(static_cast<int>(n_mobile));
  std::array<CellList::Neighbor, 14> nb;
  out.size = 0;
  const int ncell = cells.nx() * cells.ny() * cells.nz();
  for (int c = 0; c < ncell; ++c) {
    const int m = cells.half_neighbors(c, nb);
    reserve_found(out, static_cast<std::size_t>(cells.end(c) - cells.begin(c)) * most_candidates(cells, nb, m));
    std::uint32_t* const owner = out.owner.data();
    std::uint32_t* const partner = out.partner.data();
    std::size_t found = out.size;
    for (const std::uint32_t* pa = cells.begin(c); pa != cells.end(c); ++pa) {
      const std::uint32_t a = *pa;
      const __m512d xa = _mm512_set1_pd(x[a].x()), ya = _mm512_set1_pd(x[a].y()), za = _mm512_set1_pd(x[a].z());
      const __m256i va = _mm256_set1_epi32(static_cast<int>(a));
      const bool a_plate = a >= n_mobile;
      for (int h = 0; h < m; ++h) {
        const Vec3& s = shift[nb[h].image];
        const __m512d sx = _mm512_set1_pd(s.x()), sy = _mm512_set1_pd(s.y()), sz = _mm512_set1_pd(s.z());
        const __m256i image = _mm256_set1_epi32(static_cast<int>(nb[h].image) << NeighborList::kImageShift);
        const __m256i a_mirror =
            _mm256_or_si256(va, _mm256_set1_epi32(static_cast<int>(26 - nb[h].image) << NeighborList::kImageShift));
        const Candidates r = candidates(cells, pa, h, nb[h]);
        for (std::size_t q = static_cast<std::size_t>(r.begin - member), e = static_cast<std::size_t>(r.end - member);
             q < e; q += 8) {
          const __mmask8 lanes = static_cast<__mmask8>(e - q >= 8 ? 0xff : (1u << (e - q)) - 1);
          const __m256i vb = _mm256_maskz_loadu_epi32(lanes, member + q);
          // (x_a - x_b) + s and its squared norm, as the portable path evaluates them.
          const __m512d dx = _mm512_add_pd(_mm512_sub_pd(xa, _mm512_maskz_loadu_pd(lanes, cx + q)), sx);
          const __m512d dy = _mm512_add_pd(_mm512_sub_pd(ya, _mm512_maskz_loadu_pd(lanes, cy + q)), sy);
          const __m512d dz = _mm512_add_pd(_mm512_sub_pd(za, _mm512_maskz_loadu_pd(lanes, cz + q)), sz);
          const __m512d d2 =
              _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dy, dy)), _mm512_mul_pd(dz, dz));
          const __mmask8 b_plate = _mm256_cmpge_epu32_mask(vb, mobile);
          const __mmask8 keep = static_cast<__mmask8>(_mm512_mask_cmp_pd_mask(lanes, d2, cut2, _CMP_LT_OQ) &
                                                      (a_plate ? ~b_plate : 0xff));
          const __mmask8 a_owns = a_plate ? 0 : static_cast<__mmask8>(b_plate | _mm256_cmplt_epu32_mask(va, vb));
          _mm256_mask_compressstoreu_epi32(owner + found, keep, _mm256_mask_blend_epi32(a_owns, vb, va));
          _mm256_mask_compressstoreu_epi32(partner + found, keep,
                                           _mm256_mask_blend_epi32(a_owns, a_mirror, _mm256_or_si256(vb, image)));
          found += static_cast<std::size_t>(__builtin_popcount(keep));
        }
      }
    }
    out.size = found;
  }
}

#endif

}  // namespace

void search_pairs_portable(const CellList& cells, const std::vector<Vec3>& x, std::size_t n_mobile, double cutoff,
                           const std::array<Vec3, 27>& shift, FoundPairs& out) {
  search_scalar(cells, x, n_mobile, cutoff, shift, out);
}

void search_pairs(const CellList& cells, const std::vector<Vec3>& x, std::size_t n_mobile, double cutoff,
                  const std::array<Vec3, 27>& shift, FoundPairs& out) {
#if defined(__x86_64__)
  static const bool avx512 = cpu_has_avx512();
  if (avx512) return search_avx512(cells, x, n_mobile, cutoff, shift, out);
#endif
  search_scalar(cells, x, n_mobile, cutoff, shift, out);
}

}  // namespace jamfarm
