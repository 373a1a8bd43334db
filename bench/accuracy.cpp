// Run time against error: for several timesteps, the error of the binary
// collision (against the analytic spring-dashpot) and of the steady plate
// velocity of a reference packing (against dt = 2.5e-5), beside the engine's
// particle-steps per second. Prints a Markdown table (bench/README.md).
//   build/bench/jamfarm_accuracy [T_tau]
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "engine/engine.hpp"
#include "engine/preparation.hpp"
#include "protocols/creep.hpp"

using namespace jamfarm;

struct Collision {
  double e, tc;
};

Collision collide(double dt) {
  Scene s;
  s.box = Box{6, 6, 6, true};
  s.model = paper_model(0.1);
  s.model.dt = dt;
  s.grains.add(Vec3(2.0, 3.0, 3.0));
  s.grains.add(Vec3(3.0, 3.0, 3.0));
  s.grains.v[0] = Vec3(0.5, 0, 0);
  s.grains.v[1] = Vec3(-0.5, 0, 0);
  Engine e(s);
  int in = 0;
  for (int k = 0; k < 200000; ++k) {
    e.step();
    if (e.observables().contacts) ++in;
    else if (in) break;
  }
  return {std::abs(e.velocity(0).x() - e.velocity(1).x()), in * dt};
}

int main(int argc, char** argv) {
  const double T = argc > 1 ? std::atof(argv[1]) : 6.0;
  const Box box{8, 8, 6, false};
  const ModelParams m = paper_model(0.1);
  const double e_th = restitution_coefficient(m, 0.5), tc_th = collision_time(m, 0.5);
  std::printf("| dt (tau) | e error | t_c error | v_s (D/tau) | v_s error | regime | particle-steps/s |\n");
  std::printf("| --- | --- | --- | --- | --- | --- | --- |\n");
  double v_ref = 0;
  for (double dt : {0.25e-4, 0.5e-4, 1e-4, 2e-4, 3e-4}) {
    const Collision c = collide(dt);
    // The same packing (prepared at dt = 1e-4), sheared at each dt.
    static const Scene packing = prepare_packing(box, grains_for_phi(box, 0.60), m, {}, 1).scene;
    Scene s = packing;
    s.model.dt = dt;
    CreepSpec spec;
    spec.sigma = 2e-3;
    spec.stop.t_max = T;
    spec.stop.watch_for_jam = true;
    spec.transient_fraction = 0.3;
    Engine e(s);
    const auto t0 = std::chrono::steady_clock::now();
    const RunOutcome o = run_creep(e, spec);
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double rate = static_cast<double>(s.particle_count()) * static_cast<double>(o.steps) / secs;
    if (dt == 0.25e-4) v_ref = o.v_s.value_or(0);
    std::printf("| %.2g | %+.2e | %+.2e | %.2f +- %.2f | %+.3f | %s | %.3g |\n", dt, c.e / e_th - 1, c.tc / tc_th - 1,
                o.v_s.value_or(0), o.v_s_err.value_or(0), o.v_s.value_or(0) / v_ref - 1, to_string(o.regime), rate);
    std::fflush(stdout);
  }
}
