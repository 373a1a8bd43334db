// How well does the counted fit of t_jam locate phi_J1, and how honest is its
// error? Synthetic flows on a fixed grid of phi (8 seeds each, as
// tests/test_aggregator.cpp's Lines.FewJamsAPointGivePhiJ1WithinItsError),
// each jamming after an exponential time of mean A (phi - phi_J1)^-alpha or
// cut at T, fitted by fit_lines (its bootstrap over seeds) in many draws:
// per (grid shift, A, T) the draws located, the mean and rms of
// phi_J1 - truth, the median pull (phi_J1 - truth) / error, and how many fall
// within two errors (a standard error: ~95%), and of those beyond, how many
// lie above the truth and how many below.
//   build/bench/jamfarm_j1_estimator [DRAWS]      (default 40; 200 draws: ~15 s)
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "aggregator/lines.hpp"
#include "engine/random.hpp"
#include "tests/synthetic_flows.hpp"

using namespace jamfarm;

namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  const int draws = argc > 1 ? std::atoi(argv[1]) : 40;
  const double phi_J1 = 0.60, alpha = 1.75;
  LineOptions o;
  o.bootstrap = 60;
  std::printf("| grid shift | A (tau) | T (tau) | located | mean phi_J1 - truth | rms | median pull | within 2 errors | beyond, above / below |\n");
  std::printf("| --- | --- | --- | --- | --- | --- | --- | --- | --- |\n");
  for (double shift : {0.0, 0.001, 0.0025})
    for (double A : {0.0158, 0.05})
      for (double T : {30.0, 60.0, 200.0}) {
        double bias = 0, s2 = 0;
        std::vector<double> pulls;
        int fits = 0, covered = 0, above = 0;
        for (int d = 0; d < draws; ++d) {
          Random rng(mix_seed(77, static_cast<std::uint64_t>(d)));
          const PhaseLines l = fit_lines(testing::flows_near_j1(rng, A, T, shift, 2e-3, phi_J1, alpha), o);
          if (!l.j1.ok) continue;
          ++fits;
          const double e = l.j1.phi_c - phi_J1;
          bias += e;
          s2 += e * e;
          pulls.push_back(e / l.j1.phi_c_err);
          covered += std::abs(e) <= 2 * l.j1.phi_c_err;
          above += e > 2 * l.j1.phi_c_err;
        }
        if (fits == 0) {
          std::printf("| %.4f | %.4f | %.0f | 0/%d | - | - | - | - | - |\n", shift, A, T, draws);
          continue;
        }
        std::printf("| %.4f | %.4f | %.0f | %d/%d | %+.4f | %.4f | %+.2f | %d/%d | %d / %d |\n", shift, A, T, fits,
                    draws, bias / fits, std::sqrt(s2 / fits), median(pulls), covered, fits, above,
                    fits - covered - above);
      }
  return 0;
}
