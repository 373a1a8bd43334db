#pragma once
// A deterministic random stream: the same seed gives the same numbers on every
// platform and standard library (std::mt19937_64's output is fixed by the
// standard; the distributions of <random> are not, so the conversions are ours).
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <random>

namespace jamfarm {

class Random {
 public:
  explicit Random(std::uint64_t seed) : gen_(seed) {}
  // Uniform in [0, 1), 53 random bits.
  double uniform() { return static_cast<double>(gen_() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  // A Poisson count of the given mean >= 0: by inversion below 40, else
  // the normal approximation (Box-Muller), rounded, at least 0.
  int poisson(double mean) {
    if (mean <= 0) return 0;
    if (mean < 40) {
      double p = std::exp(-mean), cdf = p;
      const double u = uniform();
      int k = 0;
      while (u > cdf && k < 1000) {
        ++k;
        p *= mean / k;
        cdf += p;
      }
      return k;
    }
    const double g = std::sqrt(-2.0 * std::log(1.0 - uniform())) * std::cos(6.283185307179586 * uniform());
    return static_cast<int>(std::max(0.0, std::round(mean + std::sqrt(mean) * g)));
  }
  // 64 random bits (a seed for a sub-stream).
  std::uint64_t bits() { return gen_(); }
  // An integer uniform in [0, n), n > 0 (53 bits: no bias to speak of for any n used here).
  std::size_t below(std::size_t n) {
    const auto k = static_cast<std::size_t>(uniform() * static_cast<double>(n));
    return k < n ? k : n - 1;
  }

 private:
  std::mt19937_64 gen_;
};

// Mixes several integers into one well-spread 64-bit seed (splitmix64 steps), so
// that seeds derived from (campaign, task, purpose) never collide by accident.
inline std::uint64_t mix_seed(std::uint64_t a, std::uint64_t b = 0, std::uint64_t c = 0) {
  auto step = [](std::uint64_t z) {
    z += 0x9e3779b97f4a7c15ull;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  };
  return step(step(step(a) ^ b) ^ c);
}

}  // namespace jamfarm
