// Numerical stability under stress: large stresses, dense packings and
// timesteps near the stability limit, for many steps. Each case either runs
// with bounded energies and overlaps or ends with the engine's error naming
// what, where and when; never a NaN or a silently wrong state.
// Prints a Markdown table (bench/README.md).
//   build/bench/jamfarm_stability [steps]      (default 1e7 per case)
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "engine/engine.hpp"
#include "engine/preparation.hpp"

using namespace jamfarm;

namespace {

struct Case {
  double phi, sigma, dt;
};

double total_energy(const Observables& o) {
  return o.kinetic_translational + o.kinetic_rotational + o.elastic_normal + o.elastic_tangential;
}

}  // namespace

int main(int argc, char** argv) {
  const auto steps = static_cast<std::int64_t>(argc > 1 ? std::atof(argv[1]) : 1e7);
  const Box box{6, 6, 4, false};
  const double dV = -4.56;  // the demo box's calibration
  const Case cases[] = {
      {0.60, 2e-3, 1e-4},  // the reference: a steady flow
      {0.66, 1e-1, 1e-4},  // 50x the paper's largest stress, dense
      {0.60, 1e-1, 1e-4},  // the same on a loose packing
      {0.70, 1e-2, 1e-4},  // the densest the preparation reaches
      {0.66, 2e-3, 5e-4},  // 5x the default timestep
      {0.66, 2e-3, 1e-3},  // 10x
      {0.66, 2e-3, 2e-3},  // near the pair's stability limit (t_c = 5e-3)
      {0.66, 2e-3, 3e-3},  // at it
      {0.66, 2e-3, 5e-3},  // beyond: must fail clearly
  };
  std::printf("| phi | sigma | dt | steps run | max overlap (D) | max K_t/N | E_end / E_max | outcome | wall s |\n");
  std::printf("| --- | --- | --- | --- | --- | --- | --- | --- | --- |\n");
  for (const Case& c : cases) {
    std::string outcome = "ran every step";
    double max_overlap = 0, max_kt = 0, e_max = 0, e_end = 0;
    std::int64_t done = 0;
    const auto t0 = std::chrono::steady_clock::now();
    try {
      Scene s = prepare_packing(box, grains_for_phi(box, c.phi, dV), paper_model(0.1), {}, 1).scene;
      s.model.dt = c.dt;
      Engine e(s);
      const double n = static_cast<double>(e.grain_count());
      const std::int64_t chunk = 1000;
      for (; done < steps; done += chunk) {
        // The creep protocol's load: a linear ramp over 0.5 tau, then constant.
        e.set_applied_stress({c.sigma * std::min(1.0, e.time() / 0.5), 0});
        e.run(chunk);
        const Observables o = e.observables();
        const double en = total_energy(o);
        if (!std::isfinite(en)) {  // the engine's checks must have caught this first
          outcome = "NON-FINITE ENERGY (not caught)";
          break;
        }
        max_overlap = std::max(max_overlap, o.max_overlap);
        max_kt = std::max(max_kt, o.kinetic_translational / n);
        e_max = std::max(e_max, en);
        e_end = en;
      }
      if (done > steps) done = steps;
    } catch (const std::exception& err) {
      outcome = std::string("error: ") + err.what();
    }
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("| %.2f | %.0e | %.0e | %lld | %.3g | %.3g | %.3g | %s | %.0f |\n", c.phi, c.sigma, c.dt,
                static_cast<long long>(done), max_overlap, max_kt, e_max > 0 ? e_end / e_max : 0.0, outcome.c_str(),
                secs);
    std::fflush(stdout);
  }
}
