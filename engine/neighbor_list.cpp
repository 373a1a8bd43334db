#include "engine/neighbor_list.hpp"

#include <algorithm>
#include <array>
#include <stdexcept>

namespace jamfarm {

void NeighborList::build(const Box& box, const std::vector<Vec3>& x, std::size_t n_mobile, double cutoff,
                         const std::vector<PairRecord>& carry) {
  if (x.size() > kIndexMask) throw std::invalid_argument("neighbour list: too many particles");
  cells_.build(box, x, cutoff);
  std::array<Vec3, 27> shift;
  for (int c = 0; c < 27; ++c) shift[c] = image_shift(box, c);
  search_pairs(cells_, x, n_mobile, cutoff, shift, found_);
  const std::size_t found = found_.size;
  const std::uint32_t* const owner = found_.owner.data();
  const std::uint32_t* const partner = found_.partner.data();

  // Counting sort by owner, then each owner's partners by index.
  start_.assign(n_mobile + 1, 0);
  for (std::size_t q = 0; q < found; ++q) ++start_[owner[q] + 1];
  for (std::size_t i = 0; i < n_mobile; ++i) start_[i + 1] += start_[i];
  partner_.resize(found);
  fill_.assign(start_.begin(), start_.end() - 1);
  for (std::size_t q = 0; q < found; ++q) partner_[fill_[owner[q]]++] = partner[q];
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
  // Every listed pair written, kept if it touches: no branch on the state
  // (a fifth to a third of the pairs touch, unpredictably).
  std::vector<PairRecord> out(partner_.size());
  std::size_t n = 0;
  const auto grains = static_cast<std::uint32_t>(grain_map.size());
  for (std::size_t i = 0; i < owners(); ++i)
    for (std::uint32_t k = start_[i]; k < start_[i + 1]; ++k) {
      const std::uint32_t j = partner_[k] & kIndexMask;
      out[n] = {grain_map[i], j < grains ? grain_map[j] : j, u_t_[k], state_[k]};
      n += state_[k] != 0;
    }
  out.resize(n);
  sort_pairs(out);
  return out;
}

void sort_pairs(std::vector<PairRecord>& pairs) {
  std::uint32_t owners = 0;
  for (auto& p : pairs) {
    if (p.j < p.i) {
      std::swap(p.i, p.j);
      p.u_t = -p.u_t;  // the spring of r_j - r_i
    }
    owners = std::max(owners, p.i + 1);
  }
  // A counting sort by owner, then each owner's few partners by insertion:
  // linear, as the contacts are renumbered and sorted at every spatial sort
  // of the grains. (Owner indices far beyond the pairs' count, which only a
  // hand-made scene has, are sorted by comparison instead.)
  if (owners > 4 * pairs.size() + 1024) {
    std::sort(pairs.begin(), pairs.end(),
              [](const PairRecord& a, const PairRecord& b) { return a.i != b.i ? a.i < b.i : a.j < b.j; });
    return;
  }
  std::vector<std::uint32_t> start(std::size_t{owners} + 1, 0);
  for (const auto& p : pairs) ++start[p.i + 1];
  for (std::uint32_t i = 0; i < owners; ++i) start[i + 1] += start[i];
  std::vector<PairRecord> sorted(pairs.size());
  std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
  for (const auto& p : pairs) sorted[fill[p.i]++] = p;
  for (std::uint32_t i = 0; i < owners; ++i)
    for (std::uint32_t k = start[i] + 1; k < start[i + 1]; ++k) {
      const PairRecord v = sorted[k];
      std::uint32_t q = k;
      for (; q > start[i] && sorted[q - 1].j > v.j; --q) sorted[q] = sorted[q - 1];
      sorted[q] = v;
    }
  pairs.swap(sorted);
}

}  // namespace jamfarm
