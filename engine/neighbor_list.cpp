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
