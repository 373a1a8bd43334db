#pragma once
// max over i < n of value(i) >= 0, as four independent chains: one serial
// chain of maxima waits on each one's latency, four overlap. A maximum is
// exact in any order (a NaN is skipped either way and caught elsewhere).
#include <algorithm>
#include <cstddef>

namespace jamfarm {

template <class Value>
inline double max_over(std::size_t n, Value value) {
  double m[4] = {0, 0, 0, 0};
  std::size_t i = 0;
  for (; i + 4 <= n; i += 4)
    for (std::size_t c = 0; c < 4; ++c) m[c] = std::max(m[c], value(i + c));
  for (; i < n; ++i) m[0] = std::max(m[0], value(i));
  return std::max(std::max(m[0], m[1]), std::max(m[2], m[3]));
}

}  // namespace jamfarm
