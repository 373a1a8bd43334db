#include "engine/neighbor_list.hpp"

#include <algorithm>
#include <array>
#include <stdexcept>


namespace jamfarm {

void NeighborList::build(const Box& box, const std::vector<Vec3>& x, std::size_t n_mobile, double cutoff,
                         const std::vector<PairRecord>& carry) {
  if (x.size() > kIndexMask) throw std::invalid_argument("neighbour list: too many particles");
  cells_.build(box, x, cutoff);
  const double cut2 = cutoff * cutoff;
  std::array<Vec3, 27> shift;
  for (int c = 0; c < 27; ++c) shift[c] = image_shift(box, c);
  std::array<CellList::Neighbor, 14> nb;

  // Every pair of neighbouring particles once (half stencil), plate-plate pairs
  // skipped; each recorded under its owner: the grain, or the lower grain.
  // Without branches on the distance: each candidate is written and kept
  // only if it is in range (about half are, unpredictably).
  std::size_t found = 0;
  const int ncell = cells_.nx() * cells_.ny() * cells_.nz();
  for (int c = 0; c < ncell; ++c) {
    const int m = cells_.half_neighbors(c, nb);
    for (const std::uint32_t* pa = cells_.begin(c); pa != cells_.end(c); ++pa) {
      const std::uint32_t a = *pa;
      const Vec3 xa = x[a];
      const bool a_plate = a >= n_mobile;
      for (int h = 0; h < m; ++h) {
        const Vec3& s = shift[nb[h].image];
        const std::uint32_t* pb = h == 0 ? pa + 1 : cells_.begin(nb[h].cell);
        const std::uint32_t* const pe = cells_.end(nb[h].cell);
        if (found + static_cast<std::size_t>(pe - pb) > found_.size())
          found_.resize(std::max(2 * found_.size(), found + static_cast<std::size_t>(pe - pb)) + 1024);
        const std::uint32_t image = static_cast<std::uint32_t>(nb[h].image) << kImageShift;
        const std::uint32_t mirror = static_cast<std::uint32_t>(26 - nb[h].image) << kImageShift;
        for (; pb != pe; ++pb) {
          const std::uint32_t b = *pb;
          const bool b_plate = b >= n_mobile;
          const bool keep = !(a_plate && b_plate) && (xa - x[b] + s).squaredNorm() < cut2;
          // x_a - x_b + s is the separation; owned by b it is x_b - x_a - s.
          const bool a_owns = !a_plate && (b_plate || a < b);
          found_[found] = a_owns ? std::pair{a, b | image} : std::pair{b, a | mirror};
          found += keep;
        }
      }
    }
  }
  // Counting sort by owner, then each owner's partners by index.
  start_.assign(n_mobile + 1, 0);
  for (std::size_t q = 0; q < found; ++q) ++start_[found_[q].first + 1];
  for (std::size_t i = 0; i < n_mobile; ++i) start_[i + 1] += start_[i];
  partner_.resize(found);
  fill_.assign(start_.begin(), start_.end() - 1);
  for (std::size_t q = 0; q < found; ++q) partner_[fill_[found_[q].first]++] = found_[q].second;
  for (std::size_t i = 0; i < n_mobile; ++i) {
    const std::uint32_t b = start_[i], e = start_[i + 1];
    for (std::uint32_t k = b + 1; k < e; ++k) {  // insertion sort: lists are short
      const std::uint32_t v = partner_[k];
      std::uint32_t q = k;
      while (q > b && (partner_[q - 1] & kIndexMask) > (v & kIndexMask)) {
        partner_[q] = partner_[q - 1];
        --q;
      }
      partner_[q] = v;
    }
  }

  // Both the list of an owner and the carried pairs are sorted by partner.
  u_t_.assign(partner_.size(), Vec3::Zero());
  state_.assign(partner_.size(), 0);
  auto c = carry.begin();
  for (std::size_t i = 0; i < n_mobile && c != carry.end(); ++i) {
    for (std::uint32_t k = start_[i]; k < start_[i + 1] && c != carry.end() && c->i == i; ++k) {
      const std::uint32_t j = partner_[k] & kIndexMask;
      while (c != carry.end() && c->i == i && c->j < j) ++c;
      if (c != carry.end() && c->i == i && c->j == j) {
        u_t_[k] = c->u_t;
        state_[k] = c->state;
      }
    }
    while (c != carry.end() && c->i == i) ++c;  // pairs no longer listed have separated
  }
}

std::vector<PairRecord> NeighborList::touching(const std::vector<std::uint32_t>& grain_map) const {
  std::vector<PairRecord> out;
  const auto n = static_cast<std::uint32_t>(grain_map.size());
  for (std::size_t i = 0; i < owners(); ++i)
    for (std::uint32_t k = start_[i]; k < start_[i + 1]; ++k) {
      if (!state_[k]) continue;
      const std::uint32_t j = partner_[k] & kIndexMask;
      out.push_back({grain_map[i], j < n ? grain_map[j] : j, u_t_[k], state_[k]});
    }
  sort_pairs(out);
  return out;
}

void sort_pairs(std::vector<PairRecord>& pairs) {
  for (auto& p : pairs)
    if (p.j < p.i) {
      std::swap(p.i, p.j);
      p.u_t = -p.u_t;  // the spring of r_j - r_i
    }
  const auto before = [](const PairRecord& a, const PairRecord& b) { return a.i != b.i ? a.i < b.i : a.j < b.j; };
  // The list's own contacts come in this order already (owners ascending,
  // each one's partners by index): then checking is all that is needed.
  if (!std::is_sorted(pairs.begin(), pairs.end(), before)) std::sort(pairs.begin(), pairs.end(), before);
}

}  // namespace jamfarm
