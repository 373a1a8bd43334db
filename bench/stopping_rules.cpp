// Do the stopping rules change any outcome? Each packing is sheared three
// ways: with the default rules (a jam stops the run after jam_dwell; a flow
// stops once v_s is known to v_rel_error), with watch_for_jam (only a jam
// stops it; what campaigns near phi_J1 use), and straight to T_max
// (run_to_t_max). Prints a Markdown table of regime, t_jam, v_s and steps
// (bench/README.md).
//   build/bench/jamfarm_stopping_rules [T_max]
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "engine/engine.hpp"
#include "engine/preparation.hpp"
#include "protocols/creep.hpp"

using namespace jamfarm;

namespace {

std::string t_jam_text(const RunOutcome& o) {
  if (!o.t_jam) return "-";
  char b[32];
  std::snprintf(b, sizeof b, "%.2f", *o.t_jam);
  return b;
}

std::string v_s_text(const RunOutcome& o) {
  if (!o.v_s) return "-";
  char b[48];
  std::snprintf(b, sizeof b, "%.3g +- %.2g", *o.v_s, o.v_s_err.value_or(0));
  return b;
}

}  // namespace

int main(int argc, char** argv) {
  const double T = argc > 1 ? std::atof(argv[1]) : 30.0;
  // The demo's box and its calibration (N_max 183: dV = -4.56 D^3).
  const Box box{6, 6, 4, false};
  const double dV = -4.56;
  std::printf("| phi | sigma | seed | rules: regime, t_jam, v_s, steps | watch_for_jam: regime, t_jam, v_s, steps | "
              "to T_max: regime, t_jam, v_s, steps | same outcome |\n");
  std::printf("| --- | --- | --- | --- | --- | --- | --- |\n");
  long long steps[3] = {0, 0, 0};
  int same = 0, rows = 0, same_watch = 0;
  for (double sigma : {2e-3, 1e-4})
    for (double phi : {0.58, 0.62, 0.64, 0.66})
      for (unsigned seed : {1u, 2u}) {
        const Scene packing = prepare_packing(box, grains_for_phi(box, phi, dV), paper_model(0.1), {}, seed).scene;
        RunOutcome o[3];
        for (int mode = 0; mode < 3; ++mode) {
          CreepSpec spec;
          spec.sigma = sigma;
          spec.stop.t_max = T;
          spec.stop.watch_for_jam = mode == 1;
          spec.stop.run_to_t_max = mode == 2;
          Engine e(packing);
          o[mode] = run_creep(e, spec);
          steps[mode] += o[mode].steps;
        }
        // The same outcome: the same regime, the same t_jam (to a sample), v_s within 3 joint errors.
        auto agree = [&](const RunOutcome& a, const RunOutcome& b) {
          if (a.regime != b.regime) return false;
          if (a.t_jam.has_value() != b.t_jam.has_value()) return false;
          if (a.t_jam && std::abs(*a.t_jam - *b.t_jam) > 0.011) return false;
          if (a.v_s && b.v_s)
            return std::abs(*a.v_s - *b.v_s) <=
                   3 * std::hypot(a.v_s_err.value_or(0), b.v_s_err.value_or(0));
          return true;
        };
        const bool s = agree(o[0], o[2]);
        same += s;
        same_watch += agree(o[1], o[2]);
        ++rows;
        std::printf("| %.2f | %.0e | %u |", phi, sigma, seed);
        for (const RunOutcome& r : o)
          std::printf(" %s, %s, %s, %lld |", to_string(r.regime), t_jam_text(r).c_str(), v_s_text(r).c_str(),
                      static_cast<long long>(r.steps));
        std::printf(" %s |\n", s ? "yes" : (agree(o[1], o[2]) ? "with watch_for_jam" : "NO"));
        std::fflush(stdout);
      }
  std::printf("\n%d of %d packings: the default rules give the outcome of the run to T_max = %g tau; with "
              "watch_for_jam %d of %d.\n",
              same, rows, T, same_watch, rows);
  std::printf("Steps: rules %lld, watch_for_jam %lld, to T_max %lld: the rules save %.0f%%, watch_for_jam %.0f%%.\n",
              steps[0], steps[1], steps[2], 100.0 * (1.0 - static_cast<double>(steps[0]) / static_cast<double>(steps[2])),
              100.0 * (1.0 - static_cast<double>(steps[1]) / static_cast<double>(steps[2])));
}
