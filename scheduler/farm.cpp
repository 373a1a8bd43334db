#include "scheduler/farm.hpp"

#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <map>
#include <mutex>
#include <set>
#include <sstream>

#include "engine/scene_io.hpp"
#include "protocols/creep.hpp"
#include "protocols/outcome_json.hpp"
#include "protocols/shear_modulus.hpp"
#include "protocols/stress_cycle.hpp"
#include "scheduler/tasks.hpp"

namespace jamfarm {

using nlohmann::json;

namespace {

constexpr char kCheckpointMagic[8] = {'J', 'F', 'T', 'A', 'S', 'K', '0', '1'};

double calibrated_dV(const CampaignSpec& spec, Catalog& catalog, const FarmOptions& o) {
  if (spec.phi_mode == CampaignSpec::PhiMode::nominal) return 0.0;
  if (spec.phi_mode == CampaignSpec::PhiMode::fixed) return spec.dV;
  const json params = calibration_params(spec);
  const std::string hash = content_hash(params.dump());
  if (auto stored = catalog.calibration(hash)) return (*stored)["dV"].get<double>();
  if (o.progress) std::cerr << "jamfarm: calibrating phi (SI Eq. S1) for this geometry...\n";
  const Calibration c = calibrate_phi(spec.geometry, spec.model, spec.preparation, spec.calibration, spec.engine);
  json probes = json::array();
  for (const auto& p : c.probes) probes.push_back({{"n", p.n}, {"jammed", p.jammed}, {"max_pressure", p.max_pressure}});
  catalog.store_calibration(hash, params.dump(),
                            {{"n_max", c.n_max}, {"dV", c.dV}, {"phi_nominal_max", c.phi_nominal_max},
                             {"phi_rcp", c.phi_rcp}, {"probes", probes}});
  if (o.progress)
    std::cerr << "jamfarm: N_max = " << c.n_max << " (nominal phi " << c.phi_nominal_max << "), dV = " << c.dV
              << " D^3\n";
  return c.dV;
}

json series_json(const RunOutcome& o) {
  json rows = json::array();
  for (const Sample& x : o.series) rows.push_back({x.t, x.sigma, x.x, x.v, x.K_t, x.K_r, x.U_n, x.U_t, x.Z, x.P, x.sliding});
  json j{{"columns", {"t", "sigma", "x", "v", "K_t", "K_r", "U_n", "U_t", "Z", "P", "sliding"}}, {"rows", rows}};
  if (!o.cycle_curve.empty()) {
    json c = json::array();
    for (const auto& [s, x] : o.cycle_curve) c.push_back({s, x});
    j["cycle_curve"] = c;
  }
  return j;
}

class Progress {
 public:
  Progress(int total, bool on) : total_(total), on_(on && isatty(STDERR_FILENO)), t0_(clock::now()) {}
  void update(int done, int failed) {
    if (!on_) return;
    const double min = std::chrono::duration<double>(clock::now() - t0_).count() / 60.0;
    const double rate = min > 0 ? (done + failed) / min : 0;
    const double eta = rate > 0 ? (total_ - done - failed) / rate : 0;
    std::fprintf(stderr, "\r[%d/%d] failed %d, %.1f tasks/min, ETA %.1f min   ", done + failed, total_, failed, rate,
                 eta);
    std::fflush(stderr);
  }
  ~Progress() {
    if (on_) std::fprintf(stderr, "\n");
  }

 private:
  using clock = std::chrono::steady_clock;
  int total_;
  bool on_;
  clock::time_point t0_;
};

}  // namespace

json run_task(const TaskRecord& task, Catalog& catalog, const std::atomic<bool>* stop, bool& interrupted,
              json& series) {
  interrupted = false;
  const CampaignSpec s = parse_campaign(json::parse(task.params), "task " + std::to_string(task.id));
  const auto packing = catalog.packing(task.packing_hash);
  if (!packing) throw std::runtime_error("its packing " + task.packing_hash + " is not in the catalog");
  std::istringstream in(*packing);
  Scene scene = read_scene_json(in, "packing " + task.packing_hash);
  scene.model.mu = task.mu;
  RunOutcome out;
  if (task.protocol == "creep") {
    CreepSpec spec = s.creep_spec;
    spec.sigma = task.sigma;
    std::unique_ptr<Engine> engine;
    const auto cp = catalog.checkpoint(task.id);
    std::istringstream cin_(cp ? *cp : std::string());
    if (cp) {
      char magic[8];
      cin_.read(magic, 8);
      if (!cin_ || std::memcmp(magic, kCheckpointMagic, 8) != 0) throw std::runtime_error("corrupt checkpoint");
      engine = std::make_unique<Engine>(Engine::load_checkpoint(cin_));
    } else {
      engine = std::make_unique<Engine>(scene, s.engine);
      engine->set_mu(task.mu);
    }
    CreepRun run(*engine, spec);
    if (cp) run.load(cin_);
    auto last = std::chrono::steady_clock::now();
    const auto every = std::chrono::duration<double>(60.0 * s.checkpoint_minutes);
    auto save = [&] {
      std::ostringstream os;
      os.write(kCheckpointMagic, 8);
      engine->save_checkpoint(os);
      run.save(os);
      catalog.store_checkpoint(task.id, os.str(), run.time());
    };
    // Chunks of 1 tau: between them a checkpoint, or a stop on request.
    const auto chunk = std::max<std::int64_t>(1, std::llround(1.0 / spec.sample_interval));
    while (!run.advance(chunk)) {
      if (stop && stop->load()) {
        save();
        interrupted = true;
        return json();
      }
      if (std::chrono::steady_clock::now() - last > every) {
        save();
        last = std::chrono::steady_clock::now();
      }
    }
    out = run.finish();
  } else if (task.protocol == "cycle") {
    CycleSpec spec = s.cycle_spec;
    spec.sigma = task.sigma;
    out = run_stress_cycle(scene, spec, s.engine);
  } else {
    ModulusSpec spec = s.modulus_spec;
    spec.creep.sigma = task.sigma;
    out = run_shear_modulus(scene, spec, s.engine);
  }
  series = series_json(out);
  return outcome_to_json(out);
}

FarmReport run_campaign(const CampaignSpec& spec, Catalog& catalog, const FarmOptions& o) {
  FarmReport report;
  catalog.register_campaign(spec.name, spec.canonical.dump(), content_hash(spec.canonical.dump()), o.code_version);
  const double dV = calibrated_dV(spec, catalog, o);
  report.dV = dV;
  const TaskPlan plan = plan_tasks(spec, dV);
  report.new_tasks = catalog.add_tasks(plan.tasks);
  std::vector<TaskRecord> todo = catalog.runnable(o.retry_failed);
  report.total = static_cast<int>(todo.size());
  if (o.threads > 0) omp_set_num_threads(o.threads);

  // Stage 1: every packing the tasks need, each prepared once.
  std::vector<std::string> missing;
  {
    std::set<std::string> seen;
    for (const auto& t : todo)
      if (seen.insert(t.packing_hash).second && !catalog.packing(t.packing_hash)) missing.push_back(t.packing_hash);
  }
  std::map<std::string, json> params = plan.packings;
  for (const auto& t : todo)  // tasks of earlier spec versions carry their packing in their params
    if (!params.count(t.packing_hash)) {
      const json p = json::parse(t.params);
      params[t.packing_hash] = {{"what", "packing"}, {"geometry", p["geometry"]}, {"model", p["model"]},
                                {"preparation", p["preparation"]}, {"dV", p["phi_calibration"]["dV"]},
                                {"phi", t.phi}, {"seed", t.seed}, {"engine", p["engine"]}};
      if (p["preparation"]["variant"] == "friction") params[t.packing_hash]["mu"] = t.mu;
    }
  std::map<std::string, std::string> packing_error;
  std::mutex error_mutex;
#pragma omp parallel for schedule(dynamic, 1)
  for (std::size_t k = 0; k < missing.size(); ++k) {
    if (o.stop && o.stop->load()) continue;
    const json& p = params.at(missing[k]);
    try {
      const PreparedPacking pk = prepare_from_params(p, spec.engine);
      std::ostringstream os;
      write_scene_json(pk.scene, os);
      catalog.store_packing(missing[k], p.dump(), os.str(),
                            {{"grains", pk.scene.grains.size()},
                             {"phi", phi_of_grains(pk.scene.box, pk.scene.grains.size(), p["dV"].get<double>())},
                             {"phi_nominal", pk.scene.nominal_phi()},
                             {"pressure", pk.pressure},
                             {"Z", pk.contact_number},
                             {"steps", pk.steps}});
    } catch (const std::exception& e) {
      std::lock_guard lock(error_mutex);
      packing_error[missing[k]] = e.what();
    }
  }

  // Stage 2: the runs, most expensive first.
  std::sort(todo.begin(), todo.end(), [](const TaskRecord& a, const TaskRecord& b) {
    return a.priority != b.priority ? a.priority > b.priority : a.id < b.id;
  });
  Progress progress(report.total, o.progress);
  std::mutex report_mutex;
#pragma omp parallel for schedule(dynamic, 1)
  for (std::size_t k = 0; k < todo.size(); ++k) {
    const TaskRecord& t = todo[k];
    if (o.stop && o.stop->load()) {
      std::lock_guard lock(report_mutex);
      ++report.skipped;
      continue;
    }
    const auto t0 = std::chrono::steady_clock::now();
    auto seconds = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
    bool ok = false, interrupted = false;
    try {
      catalog.start(t.id, o.host);
      if (auto it = packing_error.find(t.packing_hash); it != packing_error.end())
        throw std::runtime_error("the packing cannot be prepared: " + it->second);
      json series;
      const json outcome = run_task(t, catalog, o.stop, interrupted, series);
      if (!interrupted) {
        catalog.finish(t.id, outcome, series, seconds());
        ok = true;
      }
    } catch (const sql::SqliteError&) {
      throw;  // the catalog itself failed: nothing more can be recorded
    } catch (const std::exception& e) {
      try {
        catalog.fail(t.id, e.what(), seconds());
      } catch (const std::exception&) {
      }
    }
    std::lock_guard lock(report_mutex);
    if (interrupted) ++report.interrupted;
    else if (ok) ++report.done;
    else ++report.failed;
    progress.update(report.done, report.failed);
    if (o.after_task) o.after_task(report.done + report.failed);
  }
  report.stopped = o.stop && o.stop->load();
  return report;
}

}  // namespace jamfarm
