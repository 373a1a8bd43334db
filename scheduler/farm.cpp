#include "scheduler/farm.hpp"

#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <functional>
#include <iostream>
#include <map>
#include <mutex>
#include <optional>
#include <set>

#include "scheduler/lap_clock.hpp"
#include "scheduler/progress.hpp"
#include "scheduler/task_runner.hpp"
#include "scheduler/tasks.hpp"

namespace jamfarm {

using nlohmann::json;

namespace {

// The first catalog failure of a parallel stage, thrown once the stage is over.
class CatalogFailure {
 public:
  void keep(const sql::SqliteError& e) {
    std::lock_guard lock(mutex_);
    if (!error_) error_.emplace(e);
    failed_.store(true);
  }
  bool failed() const { return failed_.load(); }
  void rethrow() const {
    if (error_)
      throw sql::SqliteError(std::string(error_->what()) +
                                 "; the farm stopped there: everything stored before is kept, and jamfarm resume "
                                 "continues once the cause is removed",
                             error_->code);
  }

 private:
  std::mutex mutex_;
  std::atomic<bool> failed_{false};
  std::optional<sql::SqliteError> error_;
};

double calibrated_dV(const CampaignSpec& spec, Catalog& catalog, const FarmOptions& o) {
  if (spec.phi_mode == CampaignSpec::PhiMode::nominal) return 0.0;
  if (spec.phi_mode == CampaignSpec::PhiMode::fixed) return spec.dV;
  const json params = calibration_params(spec);
  const std::string hash = content_hash(params.dump());
  if (auto stored = catalog.calibration(hash)) return (*stored)["dV"].get<double>();
  if (!o.calibration_from.empty()) {
    // The same parameters (hash) calibrated in another catalog: the same result.
    Catalog source(o.calibration_from, Catalog::Access::read_only);
    if (auto stored = source.calibration(hash)) {
      catalog.store_calibration(hash, params.dump(), *stored);
      if (o.progress)
        std::cerr << "jamfarm: phi calibration from " << o.calibration_from << ": N_max " << (*stored)["n_max"]
                  << ", dV = " << (*stored)["dV"].dump() << " D^3\n";
      return (*stored)["dV"].get<double>();
    }
    if (o.progress)
      std::cerr << "jamfarm: " << o.calibration_from << " holds no calibration of this set-up; calibrating\n";
  }
  if (o.progress)
    std::cerr << "jamfarm: calibrating phi (SI Eq. S1) for this geometry: a bisection in N of about 10 preparations"
              << (spec.calibration.criterion == CalibrationSpec::Criterion::median ? " per seed" : "") << ", "
              << spec.calibration.seeds.size() << " seeds...\n";
  const auto listen = [&](const CalibrationProbe& p) {
    if (!o.progress) return;
    std::cerr << "jamfarm: calibration: N = " << p.n;
    if (spec.calibration.criterion == CalibrationSpec::Criterion::median) std::cerr << " (seed " << p.seed << ")";
    if (!p.fits)
      std::cerr << " jammed (the grains do not fit)" << std::endl;
    else
      std::cerr << (p.jammed ? " jammed" : " unjammed") << ", pressure " << p.max_pressure << " kn/D" << std::endl;
  };
  const Calibration c =
      calibrate_phi(spec.geometry, spec.model, spec.preparation, spec.calibration, spec.engine, listen);
  json probes = json::array();
  for (const auto& p : c.probes) {
    json probe{{"n", p.n}, {"jammed", p.jammed}, {"max_pressure", p.max_pressure}};
    if (!c.seed_n_max.empty()) probe["seed"] = p.seed;
    probes.push_back(probe);
  }
  json result{{"n_max", c.n_max}, {"dV", c.dV}, {"phi_nominal_max", c.phi_nominal_max}, {"phi_rcp", c.phi_rcp},
              {"criterion", to_string(spec.calibration.criterion)}, {"probes", probes}};
  if (!c.seed_n_max.empty()) result["seed_n_max"] = c.seed_n_max;
  catalog.store_calibration(hash, params.dump(), result);
  if (o.progress) {
    std::cerr << "jamfarm: N_max = " << c.n_max << " (nominal phi " << c.phi_nominal_max << "), dV = " << nlohmann::json(c.dV).dump()
              << " D^3";
    if (!c.seed_n_max.empty()) {
      std::cerr << " (median of the seeds' N_max:";
      for (std::size_t n : c.seed_n_max) std::cerr << " " << n;
      std::cerr << ")";
    }
    std::cerr << "\n";
  }
  return c.dV;
}

// A catalog holds one set-up: its runs are pooled by (phi, sigma, mu), so a
// spec of the same campaign may change its axes, protocols, adaptive rounds
// and engine settings (new tasks, the same physics), never the geometry, the
// contact model, the preparation or the phi calibration.
void check_same_set_up(const CampaignSpec& spec, Catalog& catalog) {
  const auto first = catalog.first_spec();
  if (!first) return;
  const CampaignSpec stored = parse_campaign(json::parse(*first), catalog.path() + " (stored spec)", SpecOrigin::stored);
  if (stored.name != spec.name) return;  // another campaign: register_campaign refuses it
  std::string differences;
  int n = 0;
  for (const char* section : {"geometry", "model", "preparation", "phi_calibration"})
    for (const auto& op : json::diff(stored.canonical[section], spec.canonical[section])) {
      const std::string pointer = op["path"].get<std::string>();
      std::string path = "$." + std::string(section);
      for (char c : pointer) path += c == '/' ? '.' : c;
      const json::json_pointer at(pointer.empty() ? "" : pointer);
      const json& a = stored.canonical[section];
      const json& b = spec.canonical[section];
      if (++n > 8) continue;
      differences += "\n  " + path + ": " + (a.contains(at) ? a.at(at).dump() : std::string("absent")) +
                     " stored, " + (b.contains(at) ? b.at(at).dump() : std::string("absent")) + " in this spec";
    }
  if (n == 0) return;
  throw std::invalid_argument(catalog.path() + ": campaign \"" + spec.name +
                              "\" was run with another set-up; its runs would be pooled with these:" + differences +
                              (n > 8 ? "\n  (and " + std::to_string(n - 8) + " more)" : std::string()) +
                              "\nUse another --db for this set-up, or put back the stored values.");
}

}  // namespace

FarmPlan plan_farm(const CampaignSpec& spec, Catalog& catalog, const FarmOptions& o) {
  // --threads holds from the start: the phi calibration prepares its seeds'
  // packings in parallel too.
  if (o.threads > 0) omp_set_num_threads(o.threads);
  check_same_set_up(spec, catalog);
  catalog.register_campaign(spec.name, spec.canonical.dump(), content_hash(spec.canonical.dump()), o.code_version);
  catalog.claim_shard(o.shard.text());
  const double dV = calibrated_dV(spec, catalog, o);
  TaskPlan plan = plan_tasks(spec, dV);
  std::erase_if(plan.tasks, [&](const TaskRecord& t) { return !o.shard.holds(t.hash); });
  int added = 0;
  if (spec.adaptive && !catalog.last_round()) {
    // An adaptive campaign's grid is its round 0.
    const std::vector<std::string> reasons(plan.tasks.size(), "round 0: the initial grid");
    added = catalog.add_round(0, plan.tasks, reasons, {{"round", 0}, {"grid", spec.phi}});
  } else if (!spec.adaptive) {
    added = catalog.add_tasks(plan.tasks);
  }
  FarmPlan f = runnable_plan(catalog, o, plan.packings);
  f.dV = dV;
  f.new_tasks = added;
  return f;
}

FarmPlan runnable_plan(Catalog& catalog, const FarmOptions& o, const std::map<std::string, json>& packing_params) {
  FarmPlan f;
  f.todo = catalog.runnable(o.retry_failed);
  std::sort(f.todo.begin(), f.todo.end(), [](const TaskRecord& a, const TaskRecord& b) {
    return a.priority != b.priority ? a.priority > b.priority : a.id < b.id;
  });
  std::set<std::string> seen;
  for (const auto& t : f.todo)
    if (seen.insert(t.packing_hash).second && !catalog.packing(t.packing_hash)) f.missing_packings.push_back(t.packing_hash);
  f.packing_params = packing_params;
  for (const auto& t : f.todo)  // tasks of earlier spec versions carry their packing in their params
    if (!f.packing_params.count(t.packing_hash)) {
      const json p = json::parse(t.params);
      json& q = f.packing_params[t.packing_hash];
      q = {{"what", "packing"}, {"geometry", p["geometry"]}, {"model", p["model"]},
           {"preparation", p["preparation"]}, {"dV", p["phi_calibration"]["dV"]},
           {"phi", t.phi}, {"seed", t.seed}, {"engine", p["engine"]}};
      if (p["preparation"]["variant"] == "friction") q["mu"] = t.mu;
    }
  return f;
}

namespace {

// Stage 1 of a farm: every packing the tasks need, each prepared once.
// Returns why each one that could not be prepared failed.
std::map<std::string, std::string> prepare_packings(const CampaignSpec& spec, Catalog& catalog, const FarmOptions& o,
                                                    const FarmPlan& plan, CatalogFailure& catalog_failure,
                                                    const std::function<bool()>& should_stop) {
  std::map<std::string, std::string> packing_error;
  std::mutex error_mutex;
  const auto& missing = plan.missing_packings;
  Progress prepared("packings", static_cast<int>(missing.size()), o.progress, o.progress_interval);
  int ready = 0;
  std::atomic<int> preparing{0};
#pragma omp parallel for schedule(dynamic, 1)
  for (std::size_t k = 0; k < missing.size(); ++k) {
    if (should_stop()) continue;
    const json& p = plan.packing_params.at(missing[k]);
    bool ok = true;
    ++preparing;
    const struct Done { std::atomic<int>& n; ~Done() { --n; } } leaving{preparing};
    try {
      const PackingResult pk =
          o.executor ? o.executor->prepare(p, spec.engine, o.stop) : prepare_packing(p, spec.engine, o.stop);
      catalog.store_packing(missing[k], p.dump(), pk.scene_json, pk.meta);
    } catch (const StopRequested&) {
      continue;  // prepared again on resume
    } catch (const sql::SqliteError& e) {
      catalog_failure.keep(e);
      continue;
    } catch (const std::exception& e) {
      std::lock_guard lock(error_mutex);
      packing_error[missing[k]] = e.what();
      ok = false;
    }
    std::lock_guard lock(error_mutex);
    ready += ok;
    prepared.update(ready, static_cast<int>(packing_error.size()), preparing.load() - 1);
  }
  return packing_error;
}

enum class TaskEnd { done, failed, interrupted, catalog_failed };

// One task of stage 2: marked running, run from its packing (and checkpoint),
// its outcome or its failure stored.
TaskEnd run_stored_task(const TaskRecord& t, Catalog& catalog, const FarmOptions& o,
                        const std::map<std::string, std::string>& packing_error, CatalogFailure& catalog_failure) {
  LapClock clock;
  try {
    catalog.start(t.id, o.host);
    if (auto it = packing_error.find(t.packing_hash); it != packing_error.end())
      throw std::runtime_error(unpackable_failure(it->second));
    const auto packing = catalog.packing(t.packing_hash);
    if (!packing) throw std::runtime_error("its packing " + t.packing_hash + " is not in the catalog");
    const TaskInput input{t, *packing, catalog.checkpoint(t.id)};
    const CheckpointSink sink = [&](const std::string& bytes, double time) {
      catalog.store_checkpoint(t.id, bytes, time, clock.lap());
    };
    const TaskResult r = o.executor ? o.executor->run(input, sink, o.stop) : run_task(input, sink, o.stop);
    if (r.interrupted) return TaskEnd::interrupted;
    catalog.finish(t.id, r.outcome, r.series, clock.lap());
    return TaskEnd::done;
  } catch (const sql::SqliteError& e) {
    catalog_failure.keep(e);  // the catalog itself failed: nothing more can be recorded
    return TaskEnd::catalog_failed;
  } catch (const std::exception& e) {
    try {
      catalog.fail(t.id, e.what(), clock.lap());
    } catch (const std::exception& f) {
      // The task stays 'running' (resume retries it); say why it is not marked failed.
      std::cerr << "jamfarm: task " << t.id << " failed (" << e.what() << ") and the catalog could not record it: "
                << f.what() << "\n";
    }
    return TaskEnd::failed;
  }
}

}  // namespace

void run_plan(const CampaignSpec& spec, Catalog& catalog, const FarmOptions& o, const FarmPlan& plan,
              FarmReport& report) {
  if (o.threads > 0) omp_set_num_threads(o.threads);
  report.total += static_cast<int>(plan.todo.size());

  // A failure of the catalog itself (disk full, a lock held past the busy
  // timeout) ends both stages: nothing more could be stored. It cannot leave
  // the parallel loop as an exception (that would abort the process), so the
  // first one is kept, the loop hands out nothing more, and it is thrown
  // after. What was stored before stays; tasks left running are resumed.
  CatalogFailure catalog_failure;
  const std::function<bool()> should_stop = [&] { return (o.stop && o.stop->load()) || catalog_failure.failed(); };

  const std::map<std::string, std::string> packing_error =
      prepare_packings(spec, catalog, o, plan, catalog_failure, should_stop);
  catalog_failure.rethrow();

  // Stage 2: the runs, most expensive first.
  Progress progress("tasks", static_cast<int>(plan.todo.size()), o.progress, o.progress_interval);
  std::mutex report_mutex;
  const auto& todo = plan.todo;
  int done = 0, failed = 0;
  std::atomic<int> running{0};
#pragma omp parallel for schedule(dynamic, 1)
  for (std::size_t k = 0; k < todo.size(); ++k) {
    if (should_stop()) {
      std::lock_guard lock(report_mutex);
      ++report.skipped;
      continue;
    }
    ++running;
    const struct Done { std::atomic<int>& n; ~Done() { --n; } } leaving{running};
    const TaskEnd end = run_stored_task(todo[k], catalog, o, packing_error, catalog_failure);
    if (end == TaskEnd::catalog_failed) continue;
    std::lock_guard lock(report_mutex);
    if (end == TaskEnd::interrupted) {
      ++report.interrupted;
    } else if (end == TaskEnd::done) {
      ++report.done;
      ++done;
    } else {
      ++report.failed;
      ++failed;
    }
    progress.update(done, failed, running.load() - 1);  // this one has ended
    if (o.after_task) o.after_task(report.done + report.failed);
  }
  catalog_failure.rethrow();
  report.stopped = o.stop && o.stop->load();
}

FarmReport run_campaign(const CampaignSpec& spec, Catalog& catalog, const FarmOptions& o) {
  FarmReport report;
  const FarmPlan plan = plan_farm(spec, catalog, o);
  report.dV = plan.dV;
  report.new_tasks = plan.new_tasks;
  run_plan(spec, catalog, o, plan, report);
  if (spec.adaptive && !report.stopped) run_rounds(spec, catalog, o, plan.dV, report);
  return report;
}

std::string host_name() {
  char buf[256] = {0};
  gethostname(buf, sizeof buf - 1);
  return buf;
}

}  // namespace jamfarm
