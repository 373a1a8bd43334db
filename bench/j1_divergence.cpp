// Do the catalogs' jams show a divergence of t_jam at all? Per catalog and
// (sigma, mu), the test of aggregator/jam_rate_divergence.hpp: phi_J1's
// counts (phi watched, jams, flow time), the power law's maximum-likelihood
// phi_J1 and alpha, the deviance an exponential t_jam loses against it, and
// its p-value; and the paper's law put to the same counts: alpha held at
// its 1.75, the phi_J1 that fits best then, the deviance that costs against
// alpha free, and its p-value: one table for bench/README.md and
// docs/paper-comparison.md.
//   build/bench/jamfarm_j1_divergence CATALOG...
#include <algorithm>
#include <cstdio>
#include <map>
#include <utility>
#include <vector>

#include "aggregator/lines.hpp"
#include "aggregator/runs.hpp"
#include "aggregator/statistics.hpp"
#include "catalog/catalog.hpp"

using namespace jamfarm;

constexpr double kPaperAlpha = 1.75;  // sigma 2e-3, mu 0.1 (shared/physics.md)

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: jamfarm_j1_divergence CATALOG...\n");
    return 2;
  }
  std::printf(
      "| catalog | sigma | mu | phi watched | jams | flow time (tau) | power law: phi_J1, alpha (max. likelihood) | "
      "exponential: phi per e-fold of t_jam | deviance lost without a divergence | p | "
      "alpha held at the paper's 1.75: phi_J1 | its deviance above alpha free | p |\n");
  std::printf("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n");
  for (int k = 1; k < argc; ++k) {
    Catalog db(argv[k], Catalog::Access::read_only);
    std::map<std::pair<double, double>, std::vector<RunRecord>> by_point;
    for (const RunRecord& r : read_runs(db)) by_point[{r.sigma, r.mu}].push_back(r);
    for (const auto& [key, runs] : by_point) {
      // As export fits them (`jamfarm export --alpha-held 1.75`); phi_J1's own
      // error is not printed, so one bootstrap replica is enough.
      LineOptions o;
      o.bootstrap = 1;
      o.alpha_held = kPaperAlpha;
      const LineFit j1 = fit_lines(runs, o).j1;
      const FitData& d = j1.data;
      double time = 0;
      for (const Count& c : d.counts) time += c.exposure;
      // (no test where no flow jammed: jam_rate_divergence says why)
      const JamRateDivergence t = j1.divergence ? *j1.divergence : jam_rate_divergence(d, 0);
      std::printf("| %s | %g | %g | %d | %d | %.0f |", argv[k], key.first, key.second, t.points, t.jams, time);
      if (!t.ok) {
        std::printf(" %s | | | |", t.reason.c_str());
      } else {
        const PowerLaw& p = t.law;
        if (p.ok)
          std::printf(" %.4f, %.2f%s |", p.phi_c, -p.exponent,
                      t.from_profile ? " (the profile's least, alpha <= 12: the free fit did not settle)" : "");
        else
          std::printf(" none (%s) |", p.reason.c_str());
        std::printf(" %.4f | %.2f | %.2g |", t.efold, std::max(0.0, t.deviance_lost), t.p_no_divergence);
      }
      if (j1.alpha_held && j1.alpha_held->ok)
        std::printf(" %.4f | %.2f | %.2g |\n", j1.alpha_held->law.phi_c, j1.alpha_held->excess,
                    p_chi2_one_dof(j1.alpha_held->excess));
      else
        std::printf(" no jams | | |\n");
    }
  }
  return 0;
}
