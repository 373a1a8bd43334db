// jamfarm run-one: one run of one protocol from the command line.
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <tuple>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "app/commands.hpp"
#include "app/user_cache.hpp"
#include "engine/preparation.hpp"
#include "engine/scene_io.hpp"
#include "protocols/outcome_json.hpp"
#include "protocols/phi_calibration.hpp"
#include "protocols/protocol.hpp"
#include "scheduler/tasks.hpp"

namespace jamfarm::app {

namespace {
struct RunOneArgs {
  double phi = 0.60, sigma = 2e-3, mu = 0.1;
  long seed = 1;
  std::string protocol = "creep", prep = "no-friction", plates = "random", scene_file, series_file;
  double size_width = 0;  // uniform size dispersity, D (0: monodisperse)
  double t_max = 100, ramp = 0.5, rate = 1e-4, skin = 0.4;
  double lx = 16, ly = 16, lz = 8;
  double dv = 0;
  bool dv_given = false, nominal = false, watch = false, no_early_stop = false, json = false;
};

[[noreturn]] void bad(const std::string& what) { throw std::invalid_argument(what); }

void validate(const RunOneArgs& a) {
  if (!(a.phi > 0 && a.phi < 0.7405))
    bad("--phi " + std::to_string(a.phi) + ": expected a volume fraction in (0, 0.74) (0.74 is the densest packing)");
  if (!(a.sigma >= 0)) bad("--sigma: the shear stress must be >= 0 (units of kn/D)");
  if (a.protocol != "cycle" && !(a.sigma > 0)) bad("--sigma: creep and modulus need sigma > 0");
  if (!(a.mu >= 0)) bad("--mu: the friction coefficient must be >= 0");
  if (!(a.t_max > 0)) bad("--T: the run length must be > 0 tau");
  if (!(a.ramp >= 0)) bad("--ramp: must be >= 0 tau");
  if (!(a.rate > 0)) bad("--rate: must be > 0 (kn/D per tau)");
  if (!(a.size_width >= 0 && a.size_width < 0.5)) bad("--dispersity: the half-width must be in [0, 0.5) D");
  if (!(a.sigma <= 1)) bad("--sigma: at most 1 kn/D (overlaps of a diameter; the paper's range is 1e-4 to 1e-1)");
  if (!(a.t_max <= 1e7)) bad("--T: at most 1e7 tau");
  for (const auto& [name, l, lo] : {std::tuple{"--lx", a.lx, 3.0}, std::tuple{"--ly", a.ly, 3.0}, std::tuple{"--lz", a.lz, 1.0}})
    if (!(l >= lo && l <= 1000)) bad(std::string(name) + ": the box length must be in [" + std::to_string(lo).substr(0, 3) + ", 1000] D");
  // The grain count before anything is allocated (about 4e5 bytes per 1000 grains).
  const double grains = a.phi * a.lx * a.ly * a.lz / (std::numbers::pi / 6);
  if (grains > 2e6) bad("the box holds ~" + std::to_string(static_cast<long>(grains)) + " grains, more than the 2e6 run-one takes");
  if (a.seed < 0) bad("--seed: expected an integer >= 0");
  if (!std::isfinite(a.dv) || std::abs(a.dv) >= a.lx * a.ly * a.lz)
    bad("--dv: expected a finite plate protrusion smaller than the box volume (D^3)");
  if (!(a.skin > 0 && a.skin <= 2)) bad("--skin: expected a neighbour skin in (0, 2] D");
}

// The phi calibration of a set-up (SI Eq. S1), from a per-user cache when
// this set-up was calibrated before ($XDG_CACHE_HOME/jamfarm, else
// ~/.cache/jamfarm), with the time it will take said up front otherwise.
double cached_calibration(const Box& box, const ModelParams& model, const PreparationSpec& prep,
                          const EngineOptions& options) {
  const CalibrationSpec spec;
  nlohmann::json key{{"box", {box.lx, box.ly, box.lz}},
                     {"plates", {to_string(prep.plates.kind), prep.plates.thickness, prep.plates.source_phi,
                                 prep.plates.spacing, prep.plates.jitter_xy, prep.plates.jitter_z}},
                     {"sizes", {to_string(prep.sizes.kind), prep.sizes.width, prep.sizes.ratio, prep.sizes.fraction}},
                     {"model", {model.kn, model.kt, model.gamma_n, model.gamma_t, model.dt}},
                     {"preparation", {prep.initial_diameter, prep.inflation_time, prep.damping, prep.kinetic_threshold}},
                     {"calibration", {spec.phi_rcp, spec.seeds, to_string(spec.criterion), spec.pressure_threshold}},
                     {"skin", options.skin}};
  const std::filesystem::path dir = user_cache_dir();
  const std::filesystem::path file = dir.empty() ? dir : dir / ("calibration-" + content_hash(key.dump()) + ".json");
  if (!file.empty() && std::filesystem::exists(file)) {
    try {
      const nlohmann::json c = nlohmann::json::parse(std::ifstream(file));
      std::cerr << "jamfarm: phi calibration of this set-up from " << file.string() << ": N_max " << c["n_max"]
                << ", dV " << c["dV"].dump() << " D^3\n";
      return c["dV"].get<double>();
    } catch (const std::exception&) {
      // A damaged cache entry: calibrate again and overwrite it.
    }
  }
  // About 12 preparations per seed, each ~inflation + a few tau of relaxation.
  const double grains = 0.64 * box.volume() / (std::numbers::pi / 6);
  const double minutes = 12.0 * static_cast<double>(spec.seeds.size()) * grains *
                         (prep.inflation_time + 4.0) / model.dt / 1.0e7 / 60.0;
  std::cerr << "jamfarm: calibrating phi for a " << box.lx << " x " << box.ly << " x " << box.lz
            << " gap (SI Eq. S1): about " << std::max(1.0, std::round(minutes)) << " core-minutes, once per set-up "
            << "(cached" << (file.empty() ? " nowhere: no HOME" : " in " + dir.string()) << ")\n";
  const Calibration c = calibrate_phi(box, model, prep, spec, options);
  std::cerr << "jamfarm: N_max = " << c.n_max << " (nominal phi " << c.phi_nominal_max << "), --dv "
            << nlohmann::json(c.dV).dump() << "\n";
  if (!file.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    std::ofstream(file) << nlohmann::json{{"n_max", c.n_max}, {"dV", c.dV}, {"key", key}}.dump() << "\n";
  }
  return c.dV;
}

void run_one(const RunOneArgs& a) {
  validate(a);
  const ModelParams model = paper_model(a.mu);
  EngineOptions options;
  options.skin = a.skin;
  Scene packing;
  nlohmann::json info;
  if (!a.scene_file.empty()) {
    packing = read_scene_file(a.scene_file, model);
    packing.model.mu = a.mu;
    info["scene"] = a.scene_file;
  } else {
    const Box box{a.lx, a.ly, a.lz, false};
    PreparationSpec prep;
    prep.variant = preparation_variant_from_string(a.prep);
    prep.plates.kind = plate_kind_from_string(a.plates);
    if (a.size_width > 0) {
      prep.sizes.kind = GrainSizes::Kind::uniform;
      prep.sizes.width = a.size_width;
    }
    double dv = a.dv;
    if (!a.dv_given && !a.nominal) dv = cached_calibration(box, model, prep, options);
    const std::size_t n = grains_for_phi(box, a.phi, dv, prep.sizes);
    info["grains"] = n;
    info["dV"] = dv;
    info["phi"] = phi_of_grains(box, n, dv, prep.sizes);
    info["phi_nominal"] = phi_of_grains(box, n, 0, prep.sizes);
    info["plates"] = a.plates;
    packing = prepare_packing(box, n, model, prep, static_cast<std::uint64_t>(a.seed), options).scene;
  }
  ProtocolSpecs specs;
  specs.creep.ramp_time = specs.modulus.creep.ramp_time = a.ramp;
  specs.creep.stop.t_max = specs.modulus.creep.stop.t_max = a.t_max;
  specs.creep.stop.watch_for_jam = a.watch;
  specs.creep.stop.run_to_t_max = a.no_early_stop;
  specs.cycle.rate = a.rate;
  const RunOutcome out = *run_protocol(protocol_from_string(a.protocol), packing, a.sigma, specs, options);
  if (!a.series_file.empty()) {
    std::ofstream s(a.series_file);
    if (!s) throw std::runtime_error(a.series_file + ": cannot open for writing");
    write_series_csv(out, s);
  }
  nlohmann::json j = outcome_to_json(out);
  j.update(info);
  if (a.json) {
    std::cout << j.dump() << "\n";
    return;
  }
  auto show = [&](const char* key) { return j[key].is_null() ? std::string("-") : j[key].dump(); };
  std::cout << "protocol " << out.protocol << ", regime " << to_string(out.regime) << " (" << out.stop_reason
            << " after " << out.sim_time << " tau, " << out.steps << " steps, " << out.wall_seconds << " s)\n";
  if (info.contains("phi")) std::cout << "phi " << show("phi") << " (nominal " << show("phi_nominal") << ", " << show("grains") << " grains)\n";
  std::cout << "v_s " << show("v_s") << " +- " << show("v_s_err") << " D/tau, eta " << show("eta") << " +- "
            << show("eta_err") << "\n"
            << "t_jam " << (out.censored ? "censored at " + std::to_string(out.t_end) : show("t_jam")) << " tau, displacement "
            << show("displacement") << " D (strain " << show("strain") << ")";
  if (out.residual) std::cout << ", residual after unloading " << *out.residual << " D";
  std::cout << "\n";
  if (out.slip) std::cout << "slip Delta L " << *out.slip << " D\n";
  if (out.G) std::cout << "G " << *out.G << " +- " << show("G_err") << " kn/D\n";
  std::cout << "Z " << out.averages.Z << ", P " << out.averages.P << " kn/D, K_t " << out.averages.K_t << ", K_r "
            << out.averages.K_r << ", U_n " << out.averages.U_n << ", U_t " << out.averages.U_t << ", sliding "
            << out.averages.sliding << "\n"
            << "Q6 " << out.q6 << " (max " << out.q6_max << (out.ordered ? ", ORDERED" : "") << "), wall slip "
            << out.profile.wall_slip() << "\n";
}
}  // namespace

void add_run_one_command(CLI::App& app) {
  auto a = std::make_shared<RunOneArgs>();
  auto* c = app.add_subcommand("run-one", "Prepare one packing and run one protocol on it");
  c->add_option("--phi", a->phi, "volume fraction (calibrated, SI Eq. S1, unless --nominal)")->capture_default_str();
  c->add_option("--sigma", a->sigma, "applied shear stress, kn/D")->capture_default_str();
  c->add_option("--mu", a->mu, "friction coefficient")->capture_default_str();
  c->add_option("--seed", a->seed, "preparation seed")->capture_default_str();
  c->add_option("--protocol", a->protocol, "creep, cycle or modulus")
      ->capture_default_str()
      ->check(CLI::IsMember({"creep", "cycle", "modulus"}));
  c->add_option("--T", a->t_max, "longest run, tau")->capture_default_str();
  c->add_option("--ramp", a->ramp, "creep: load ramp time, tau (0: step)")->capture_default_str();
  c->add_option("--rate", a->rate, "cycle: stress rate, kn/D per tau")->capture_default_str();
  c->add_flag("--watch", a->watch, "creep: keep running to T watching for a jam");
  c->add_flag("--no-early-stop", a->no_early_stop,
              "creep: ignore the stopping rules, run to T (to check them: bench/stopping_rules.cpp)");
  c->add_option("--lx", a->lx, "box x, D")->capture_default_str();
  c->add_option("--ly", a->ly, "box y, D")->capture_default_str();
  c->add_option("--lz", a->lz, "gap, D")->capture_default_str();
  c->add_option("--prep", a->prep, "preparation: no-friction or friction")
      ->capture_default_str()
      ->check(CLI::IsMember({"no-friction", "friction"}));
  c->add_option("--plates", a->plates, "plate kind: random (a slab of a random packing) or lattice")
      ->capture_default_str()
      ->check(CLI::IsMember({"random", "lattice"}));
  c->add_option("--dispersity", a->size_width, "uniform size dispersity: diameters in [1 - w, 1 + w] D (0: none)")
      ->capture_default_str();
  c->add_option("--scene", a->scene_file, "start from this packing (jamfarm JSON or LAMMPS data) instead");
  auto* dv = c->add_option("--dv", a->dv, "plate protrusion dV of the phi calibration, D^3 (skips calibrating)");
  c->add_flag("--nominal", a->nominal, "phi is the nominal N v0 / (lx ly lz) (no calibration)")->excludes(dv);
  c->add_option("--skin", a->skin, "neighbour skin, D")->capture_default_str();
  c->add_option("--series", a->series_file, "write the decimated time series to this CSV file");
  c->add_flag("--json", a->json, "print one JSON object");
  c->callback([a, dv] {
    a->dv_given = dv->count() > 0;
    run_one(*a);
  });
}

}  // namespace jamfarm::app
