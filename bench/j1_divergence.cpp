// Do the catalogs' jams show a divergence of t_jam at all? Per catalog and
// (sigma, mu), the test of aggregator/jam_rate_divergence.hpp: phi_J1's
// counts (phi watched, jams, flow time), the power law's maximum-likelihood
// phi_J1 and alpha, the deviance an exponential t_jam loses against it, and
// its p-value: one table for bench/README.md and docs/paper-comparison.md.
//   build/bench/jamfarm_j1_divergence CATALOG...
#include <algorithm>
#include <cstdio>
#include <map>
#include <utility>
#include <vector>

#include "aggregator/lines.hpp"
#include "aggregator/runs.hpp"
#include "catalog/catalog.hpp"

using namespace jamfarm;

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: jamfarm_j1_divergence CATALOG...\n");
    return 2;
  }
  std::printf(
      "| catalog | sigma | mu | phi watched | jams | flow time (tau) | power law: phi_J1, alpha (max. likelihood) | "
      "exponential: phi per e-fold of t_jam | deviance lost without a divergence | p |\n");
  std::printf("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n");
  for (int k = 1; k < argc; ++k) {
    Catalog db(argv[k], Catalog::Access::read_only);
    std::map<std::pair<double, double>, std::vector<RunRecord>> by_point;
    for (const RunRecord& r : read_runs(db)) by_point[{r.sigma, r.mu}].push_back(r);
    for (const auto& [key, runs] : by_point) {
      const FitData d = j1_data(summarize_points(runs));
      double time = 0;
      for (const Count& c : d.counts) time += c.exposure;
      const JamRateDivergence t = jam_rate_divergence(d);
      std::printf("| %s | %g | %g | %d | %d | %.0f |", argv[k], key.first, key.second, t.points, t.jams, time);
      if (!t.ok) {
        std::printf(" %s | | | |\n", t.reason.c_str());
        continue;
      }
      const PowerLaw& p = t.law;
      if (p.ok)
        std::printf(" %.4f, %.2f |", p.phi_c, -p.exponent);
      else
        std::printf(" none (%s) |", p.reason.c_str());
      std::printf(" %.4f | %.2f | %.2g |\n", t.efold, std::max(0.0, t.deviance_lost), t.p_no_divergence);
    }
  }
  return 0;
}
