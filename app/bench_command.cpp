// jamfarm bench: the engine's figure of merit, particle-steps per second on the
// reference scene (16 x 16 x 8, the paper's parameters), one thread.
#include <unistd.h>

#include <chrono>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "app/commands.hpp"
#include "app/user_cache.hpp"
#include "engine/engine.hpp"
#include "engine/gap_profile.hpp"
#include "engine/preparation.hpp"
#include "engine/scene_io.hpp"
#include "protocols/outcome_json.hpp"
#include "protocols/sampling.hpp"

namespace jamfarm::app {

namespace {
struct BenchArgs {
  double phi = 0.60, sigma = 2e-3, mu = 0.1, skin = 0.4, prune_skin = EngineOptions{}.prune_skin;
  long steps = 20000;
  unsigned long seed = 1;
  std::string scene_file, save_scene, series;
  long every = 100;
  bool json = false, lammps_plate_mass = false, profile = false, fixed_prune_skin = false;
};

// The rate just measured, for `jamfarm plan` (app/user_cache.hpp). A cache
// that cannot be written costs nothing but the note.
// Only a run long enough to include list rebuilds is a rate to plan with.
void remember_rate(double rate, const BenchArgs& a) {
  const auto file = engine_rate_file();
  if (file.empty() || a.steps < 5000) return;
  char host[256] = {0};
  gethostname(host, sizeof host - 1);
  const std::time_t now = std::time(nullptr);
  char when[32];
  std::strftime(when, sizeof when, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  const nlohmann::json j{{"particle_steps_per_s", rate}, {"host", host},     {"when", when},
                         {"phi", a.phi},                 {"sigma", a.sigma}, {"scene", a.scene_file}};
  std::error_code ec;
  std::filesystem::create_directories(file.parent_path(), ec);
  std::ofstream out(file);
  if (out) out << j.dump() << "\n";
}

// The scene timed: a file's, or the reference scene prepared (prep_seconds).
Scene bench_scene(const BenchArgs& a, double& prep_seconds) {
  ModelParams model = paper_model(a.mu);
  if (a.lammps_plate_mass) model.top_plate_mass = ModelParams::TopPlateMass::grain;
  Scene scene;
  prep_seconds = 0;
  if (!a.scene_file.empty()) {
    scene = read_scene_file(a.scene_file, model);
    scene.model.mu = a.mu;
    scene.model.top_plate_mass = model.top_plate_mass;
  } else {
    Box box;  // the reference scene
    const auto t0 = std::chrono::steady_clock::now();
    scene = prepare_packing(box, grains_for_phi(box, a.phi), model, {}, a.seed).scene;
    prep_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  return scene;
}

// Runs a.steps steps; the seconds they took (with --series, sampled every
// a.every steps, the observables' cost kept out of the timing).
double timed_run(Engine& e, const BenchArgs& a) {
  double seconds = 0;
  if (a.series.empty()) {
    const auto t0 = std::chrono::steady_clock::now();
    e.run(a.steps);
    seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  } else {  // sampled: the observables' cost is kept out of the timing
    std::ofstream out(a.series);
    if (!out) throw std::runtime_error(a.series + ": cannot open for writing");
    std::vector<Sample> samples;
    for (long done = 0; done < a.steps;) {
      const long chunk = std::min(a.every, a.steps - done);
      const auto t0 = std::chrono::steady_clock::now();
      e.run(chunk);
      seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      done += chunk;
      samples.push_back(take_sample(e));
    }
    write_series_csv(samples, out);
  }
  return seconds;
}

void print_profile(const Engine& e) {
  const GapProfile p = gap_profile(e, 8);
  std::cout << "velocity profile across the gap (wall slip " << p.wall_slip() << "):\n"
            << "  z/D     phi     v_x (D/tau)\n";
  std::cout << "  top plate        " << p.top_velocity_x << "\n";
  for (int s = static_cast<int>(p.z.size()) - 1; s >= 0; --s)
    std::cout << "  " << p.z[s] << "  " << p.packing[s] << "  " << p.velocity_x[s] << "\n";
  std::cout << "  bottom plate     " << p.bottom_velocity_x << "\n";
}

void run_bench(const BenchArgs& a) {
  double prep_seconds = 0;
  const Scene scene = bench_scene(a, prep_seconds);
  if (!a.save_scene.empty()) write_scene_json(scene, a.save_scene);
  EngineOptions opt;
  opt.skin = a.skin;
  opt.prune_skin = a.prune_skin;
  opt.adapt_prune_skin = !a.fixed_prune_skin;
  Engine e(scene, opt);
  e.set_applied_stress({a.sigma, 0});
  const PhaseTimers before = e.timers();
  const double seconds = timed_run(e, a);
  const PhaseTimers& t = e.timers();
  const auto particles = static_cast<double>(scene.particle_count());
  const double rate = particles * static_cast<double>(a.steps) / seconds;
  const Observables o = e.observables();
  // Pairs and contacts per grain (at the end of the run).
  const auto per_grain = [&](std::size_t count) {
    return static_cast<double>(count) / static_cast<double>(scene.grains.size());
  };
  remember_rate(rate, a);
  if (a.json) {
    nlohmann::json j{{"particles", scene.particle_count()},
                     {"grains", scene.grains.size()},
                     {"steps", a.steps},
                     {"seconds", seconds},
                     {"particle_steps_per_s", rate},
                     {"skin", a.skin},
                     {"prune_skin", a.prune_skin},
                     {"prune_skin_adapted", !a.fixed_prune_skin},
                     {"prunes", t.prunes - before.prunes},
                     {"listed_pairs_per_grain", per_grain(e.neighbor_pairs())},
                     {"scanned_pairs_per_grain", per_grain(e.scanned_pairs())},
                     {"contacts_per_grain", per_grain(o.contacts)},
                     {"rebuilds", t.rebuilds - before.rebuilds},
                     {"neighbor_s", t.neighbor - before.neighbor},
                     {"forces_s", t.forces - before.forces},
                     {"integrate_s", t.integrate - before.integrate},
                     {"preparation_s", prep_seconds},
                     {"plate_velocity", o.plate_velocity.x()},
                     {"plate_displacement", o.plate_displacement.x()},
                     {"sim_time", o.time}};
    std::cout << j.dump() << "\n";
    return;
  }
  std::cout << "particles " << scene.particle_count() << " (" << scene.grains.size() << " grains + "
            << scene.bottom.size() + scene.top.size() << " plate grains), " << a.steps << " steps, skin " << a.skin
            << " D\n"
            << "particle-steps/s " << rate << " (one thread, " << seconds << " s)\n"
            << "  neighbour " << t.neighbor - before.neighbor << " s (" << t.rebuilds - before.rebuilds
            << " rebuilds), forces " << t.forces - before.forces << " s, integration "
            << t.integrate - before.integrate << " s\n"
            << "  " << per_grain(e.neighbor_pairs())
            << " listed pairs, " << per_grain(e.scanned_pairs())
            << " scanned each step (" << t.prunes - before.prunes << " prunes) and "
            << per_grain(o.contacts)
            << " contacts per grain at the end\n"
            << "  plate velocity " << o.plate_velocity.x() << " D/tau, displacement " << o.plate_displacement.x()
            << " D at t = " << o.time << " tau\n";
  if (a.profile) print_profile(e);
}
}  // namespace

void add_bench_command(CLI::App& app) {
  auto a = std::make_shared<BenchArgs>();
  auto* c = app.add_subcommand("bench", "Particle-steps per second of the engine on the reference scene");
  c->add_option("--phi", a->phi, "nominal volume fraction of the prepared packing")->capture_default_str();
  c->add_option("--sigma", a->sigma, "applied shear stress, kn/D")->capture_default_str();
  c->add_option("--mu", a->mu, "friction coefficient")->capture_default_str();
  c->add_option("--steps", a->steps, "timed steps")->capture_default_str()->check(CLI::PositiveNumber);
  c->add_option("--seed", a->seed, "preparation seed")->capture_default_str();
  c->add_option("--skin", a->skin, "neighbour skin, D")->capture_default_str()->check(CLI::PositiveNumber);
  c->add_option("--prune-skin", a->prune_skin, "skin of the pruned list scanned every step, D (0: the whole list)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  c->add_flag("--fixed-prune-skin", a->fixed_prune_skin,
              "keep the prune skin at --prune-skin (by default it halves while prunes are rare)");
  c->add_option("--scene", a->scene_file, "start from this scene (jamfarm JSON or LAMMPS data file)");
  c->add_option("--save-scene", a->save_scene, "write the starting packing here (JSON)");
  c->add_flag("--lammps-plate-mass", a->lammps_plate_mass,
              "top-plate contacts use m_eff = M/2, as the LAMMPS harness does");
  c->add_option("--series", a->series, "write the observables every --every steps to this CSV file");
  c->add_option("--every", a->every, "sampling interval of --series, steps")->capture_default_str()->check(CLI::PositiveNumber);
  c->add_flag("--json", a->json, "print one JSON object");
  c->add_flag("--profile", a->profile, "also print the density and velocity profiles across the gap");
  c->callback([a] { run_bench(*a); });
}

}  // namespace jamfarm::app
