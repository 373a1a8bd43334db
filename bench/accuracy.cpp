// Run time against error: for several timesteps and neighbour skins, the
// error of the binary collision (against the analytic spring-dashpot) and of
// the steady plate velocity and regime of reference packings (against
// dt = 2.5e-5 at the default skin), beside the engine's particle-steps per
// second and its cost per simulated tau. Prints a Markdown table
// (bench/README.md) and writes the CSV that bench/plot_accuracy.gp plots.
//   build/bench/jamfarm_accuracy [T_tau [out.csv]]
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "engine/engine.hpp"
#include "engine/preparation.hpp"
#include "protocols/creep.hpp"

using namespace jamfarm;

namespace {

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

struct Reference {
  const char* name;
  double phi;  // nominal
  unsigned seed;
};

}  // namespace

int main(int argc, char** argv) {
  const double T = argc > 1 ? std::atof(argv[1]) : 6.0;
  const std::string csv_path = argc > 2 ? argv[2] : "accuracy.csv";
  const Box box{8, 8, 6, false};
  const ModelParams m = paper_model(0.1);
  const double e_th = restitution_coefficient(m, 0.5), tc_th = collision_time(m, 0.5);
  const Reference refs[] = {{"A", 0.60, 1}, {"B", 0.60, 2}, {"C", 0.655, 1}};
  const double dts[] = {0.25e-4, 0.5e-4, 1e-4, 2e-4, 3e-4};
  const double skins[] = {0.4, 0.2, 0.6};  // the default first: the reference runs use it
  std::ofstream csv(csv_path);
  csv << "packing,dt,skin,e_error,tc_error,v_s,v_s_err,v_s_error,regime,particle_steps_per_s,seconds_per_tau\n";
  std::printf("| packing | dt (tau) | skin (D) | e error | t_c error | v_s (D/tau) | v_s error | regime | "
              "particle-steps/s | s per tau |\n");
  std::printf("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n");
  for (const Reference& r : refs) {
    // Each packing prepared once (at dt = 1e-4), then sheared at each dt and skin.
    const Scene packing = prepare_packing(box, grains_for_phi(box, r.phi), m, {}, r.seed).scene;
    double v_ref = 0;
    for (double dt : dts) {
      const Collision c = collide(dt);
      for (double skin : skins) {
        Scene s = packing;
        s.model.dt = dt;
        CreepSpec spec;
        spec.sigma = 2e-3;
        spec.stop.t_max = T;
        spec.stop.watch_for_jam = true;
        spec.transient_fraction = 0.3;
        EngineOptions opt;
        opt.skin = skin;
        Engine e(s, opt);
        const auto t0 = std::chrono::steady_clock::now();
        const RunOutcome o = run_creep(e, spec);
        const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        const double rate = static_cast<double>(s.particle_count()) * static_cast<double>(o.steps) / secs;
        const double v = o.v_s.value_or(0);
        if (dt == dts[0] && skin == skins[0]) v_ref = v;
        const double v_err = v_ref > 0 && o.v_s ? v / v_ref - 1 : NAN;
        std::printf("| %s (phi %.3f, seed %u) | %.2g | %.1f | %+.2e | %+.2e | %.2f +- %.2f | %+.3f | %s | %.3g | %.3g |\n",
                    r.name, r.phi, r.seed, dt, skin, c.e / e_th - 1, c.tc / tc_th - 1, v, o.v_s_err.value_or(0),
                    v_err, to_string(o.regime), rate, secs / o.sim_time);
        csv << r.name << ',' << dt << ',' << skin << ',' << c.e / e_th - 1 << ',' << c.tc / tc_th - 1 << ',' << v << ','
            << o.v_s_err.value_or(0) << ',' << v_err << ',' << to_string(o.regime) << ',' << rate << ','
            << secs / o.sim_time << '\n';
        std::fflush(stdout);
      }
    }
  }
}
