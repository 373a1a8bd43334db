// jamfarm plan: a campaign spec validated and laid out, running nothing: its
// axes, its tasks (--tasks), their cost, an adaptive spec's rounds, and with
// --db what a catalog already holds of it (and the rate it was run at).
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <numbers>

#include "app/commands.hpp"
#include "app/user_cache.hpp"
#include "catalog/catalog.hpp"
#include "scheduler/tasks.hpp"

namespace jamfarm::app {

namespace {

using nlohmann::json;

// Engine throughput assumed when nothing better is known (particle-steps per
// second per core, measured on the reference scene: bench/README.md).
constexpr double kReferenceRate = 1.2e7;
// Engine steps to prepare one packing, and preparations per seed of a
// calibration (a bisection in N): estimates for the cost.
constexpr double kPreparationSteps = 1.2e5;
constexpr double kCalibrationPreparations = 10;

struct PlanOptions {
  std::string spec, db;
  bool tasks = false, json = false;
  double rate = 0;  // particle-steps/s; 0: measured in --db, else the reference
};

json adaptive_plan_json(const AdaptiveSpec& a) {
  json j{{"initial_phi", initial_phi(a)}, {"round_tasks", a.round_tasks}, {"max_rounds", a.max_rounds},
         {"seeds_min", a.seeds_min},       {"seeds_max", a.seeds_max},     {"t_max_limit", a.t_max_limit},
         {"targets", json::array()}};
  for (const auto& t : a.targets) {
    json lines = json::object();
    for (Line l : kLines)
      if (t.wants(l)) lines[line_name(l)] = t.precision_of(l);
    j["targets"].push_back({{"sigma", t.sigma}, {"mu", t.mu}, {"precision", lines}});
  }
  json b = json::object();
  if (a.budget.particle_steps > 0) b["particle_steps"] = a.budget.particle_steps;
  if (a.budget.core_hours > 0) b["core_hours"] = a.budget.core_hours;
  if (a.budget.tasks > 0) b["tasks"] = a.budget.tasks;
  j["budget"] = b;
  return j;
}

// Particle-steps per second per core for the cost, and where it comes from:
// --rate, else the catalog's finished runs, else jamfarm bench's cached
// measurement, else the reference scene's.
std::pair<double, std::string> cost_rate(const PlanOptions& o, Catalog* catalog) {
  double rate = o.rate;
  std::string rate_from = "--rate";
  if (rate <= 0 && catalog) {
    const Spent s = catalog->spent();
    if (s.finished_core_hours > 0 && s.particle_steps > 0) {
      rate = s.particle_steps / (s.finished_core_hours * 3600);
      rate_from = "measured: the finished runs of " + o.db;
    }
  }
  if (rate <= 0 && !engine_rate_file().empty() && std::filesystem::exists(engine_rate_file())) {
    try {
      const json b = json::parse(std::ifstream(engine_rate_file()));
      rate = b.at("particle_steps_per_s").get<double>();
      rate_from = "measured by jamfarm bench on " + b.value("host", std::string("?")) + " at " +
                  b.value("when", std::string("?")) + ", one thread (" + engine_rate_file().string() + ")";
    } catch (const std::exception&) {
      rate = 0;  // a damaged cache: the reference below
    }
  }
  if (rate <= 0) {
    rate = kReferenceRate;
    rate_from = "the reference scene's (bench/README.md); jamfarm bench measures this machine's, --db a catalog's";
  }
  return {rate, rate_from};
}

json plan_json(const PlanOptions& o) {
  const CampaignSpec spec = read_campaign(o.spec);
  std::optional<Catalog> catalog;
  if (!o.db.empty()) catalog.emplace(o.db, Catalog::Access::read_only);
  // The tasks' identities depend on dV: a calibration is known from the spec
  // (fixed), or from the catalog; without one they are provisional.
  double dV = spec.phi_mode == CampaignSpec::PhiMode::fixed ? spec.dV : 0.0;
  std::optional<json> calibration;
  if (spec.phi_mode == CampaignSpec::PhiMode::calibrate && catalog) {
    calibration = catalog->calibration(content_hash(calibration_params(spec).dump()));
    if (calibration) dV = (*calibration)["dV"].get<double>();
  }
  const TaskPlan p = plan_tasks(spec, dV);
  std::map<std::string, TaskRecord> stored;
  if (catalog)
    for (auto& t : catalog->tasks()) stored.emplace(t.hash, std::move(t));

  json j{{"campaign", spec.name},
         {"spec", o.spec},
         {"axes", {{"phi", spec.phi}, {"sigma", spec.sigma}, {"mu", spec.mu}, {"seeds", spec.seeds}, {"zip", spec.zip}}},
         {"points", spec.points().size()},
         {"packings", p.packings.size()},
         {"phi_mode", to_string(spec.phi_mode)},
         {"task_identities", spec.phi_mode != CampaignSpec::PhiMode::calibrate || calibration ? "final" : "provisional"}};
  double cost = 0, cost_left = 0;
  std::map<std::string, int> by_protocol, by_status;
  json tasks = json::array();
  for (const auto& t : p.tasks) {
    const double c = task_cost(parse_campaign(json::parse(t.params), "task", SpecOrigin::stored));
    cost += c;
    ++by_protocol[t.protocol];
    const auto it = stored.find(t.hash);
    const std::string status = it == stored.end() ? "new" : it->second.status;
    ++by_status[status];
    if (status != "done" && status != "failed") cost_left += c;
    json task{{"hash", t.hash}, {"protocol", t.protocol}, {"phi", t.phi}, {"sigma", t.sigma}, {"mu", t.mu},
              {"seed", t.seed}, {"particle_steps", c}};
    if (catalog) task["status"] = status;
    tasks.push_back(task);
  }
  const double grains = 0.64 * spec.geometry.volume() / (std::numbers::pi / 6);
  std::size_t packings_left = p.packings.size();
  if (catalog) {
    packings_left = 0;
    for (const auto& [hash, params] : p.packings) packings_left += !catalog->packing(hash);
  }
  const double preparation = static_cast<double>(packings_left) * grains * kPreparationSteps;
  const double calibrating = spec.phi_mode == CampaignSpec::PhiMode::calibrate && !calibration
                                 ? kCalibrationPreparations * static_cast<double>(spec.calibration.seeds.size()) *
                                       grains * kPreparationSteps
                                 : 0.0;
  const auto [rate, rate_from] = cost_rate(o, catalog ? &*catalog : nullptr);
  j["by_protocol"] = by_protocol;
  if (catalog) {
    j["catalog"] = {{"db", o.db}, {"by_status", by_status}, {"tasks_in_catalog", stored.size()}};
    if (calibration) j["catalog"]["calibration"] = {{"n_max", (*calibration)["n_max"]}, {"dV", (*calibration)["dV"]}};
  }
  const double left = (catalog ? cost_left : cost) + preparation + calibrating;
  j["cost"] = {{"tasks_particle_steps", cost},
               {"preparation_particle_steps", preparation},
               {"calibration_particle_steps", calibrating},
               {"left_particle_steps", left},
               {"rate", rate},
               {"rate_from", rate_from},
               {"left_core_hours", left / rate / 3600}};
  if (spec.adaptive) j["adaptive"] = adaptive_plan_json(*spec.adaptive);
  j["tasks"] = tasks;
  return j;
}

template <class T>
void print_list(const char* name, const std::vector<T>& v) {
  std::cout << "    " << name << " (" << v.size() << "):";
  for (const auto& x : v) std::cout << " " << x;
  std::cout << "\n";
}

void print_plan(const json& j, const CampaignSpec& spec, bool list_tasks) {
  std::cout << "campaign \"" << j["campaign"].get<std::string>() << "\" (" << j["spec"].get<std::string>() << ")\n"
            << "  axes" << (spec.zip ? " (zipped: phi, sigma, mu taken together)" : "") << ":\n";
  print_list("phi", spec.phi);
  print_list("sigma", spec.sigma);
  print_list("mu", spec.mu);
  print_list("seeds", spec.seeds);
  std::cout << "  " << j["points"] << " points x " << spec.seeds.size() << " seeds: " << j["tasks"].size()
            << " tasks:";
  for (const auto& [k, v] : j["by_protocol"].items()) std::cout << " " << v << " " << k;
  std::cout << "\n  " << j["packings"] << " prepared packings (shared by the sigma and mu of a phi and seed)\n";
  if (j.contains("catalog")) {
    const json& c = j["catalog"];
    std::cout << "  in " << c["db"].get<std::string>() << ":";
    for (const auto& [k, v] : c["by_status"].items()) std::cout << " " << v << " " << k;
    std::cout << " (the catalog holds " << c["tasks_in_catalog"] << " tasks in all)\n";
    if (c.contains("calibration"))
      std::cout << "  phi calibration stored: N_max " << c["calibration"]["n_max"] << ", dV "
                << c["calibration"]["dV"].dump() << " D^3\n";
  }
  if (j["phi_mode"] == "calibrate" && j["task_identities"] == "provisional")
    std::cout << "  plus the phi calibration (once per geometry: ~" << kCalibrationPreparations
              << " preparations per seed x " << spec.calibration.seeds.size()
              << " seeds); the task hashes below are provisional until it is done\n";
  const json& c = j["cost"];
  std::cout << std::setprecision(3) << "  cost" << (j.contains("catalog") ? " left" : "") << ": at most "
            << c["left_particle_steps"].get<double>() << " particle-steps, ~" << c["left_core_hours"].get<double>()
            << " core-hours at " << c["rate"].get<double>() << " particle-steps/s ("
            << c["rate_from"].get<std::string>() << "; runs that jam or converge stop earlier)\n";
  if (spec.adaptive) {
    const AdaptiveSpec& a = *spec.adaptive;
    std::cout << "  adaptive: the above is round 0; later rounds of at most " << a.round_tasks << " tasks, at most "
              << a.max_rounds << " of them, proposed from the finished runs (docs/adaptive.md)\n";
    for (const auto& t : a.targets) {
      std::cout << "    sigma " << t.sigma << ", mu " << t.mu << ": locate";
      for (Line l : kLines)
        if (t.wants(l)) std::cout << " " << line_name(l) << " to +-" << t.precision_of(l);
      std::cout << "\n";
    }
    std::cout << "    seeds " << a.seeds_min << " per new point, at most " << a.seeds_max << "; creep runs up to "
              << a.t_max_limit << " tau\n    budget:";
    if (a.budget.particle_steps > 0) std::cout << " " << a.budget.particle_steps << " particle-steps";
    if (a.budget.core_hours > 0) std::cout << " " << a.budget.core_hours << " core-hours";
    if (a.budget.tasks > 0) std::cout << " " << a.budget.tasks << " tasks";
    if (a.budget.particle_steps <= 0 && a.budget.core_hours <= 0 && a.budget.tasks <= 0)
      std::cout << " none (the rounds end when the lines are located, or stall, or at the round cap)";
    std::cout << "\n";
  }
  if (!list_tasks) return;
  std::cout << "  tasks (hash, protocol, phi, sigma, mu, seed, particle-steps at most"
            << (j.contains("catalog") ? ", status" : "") << "):\n";
  for (const auto& t : j["tasks"]) {
    std::cout << "    " << t["hash"].get<std::string>().substr(0, 12) << "  " << std::setw(7) << std::left
              << t["protocol"].get<std::string>() << std::right << std::setprecision(6) << "  " << t["phi"].get<double>()
              << "  " << t["sigma"].get<double>() << "  " << t["mu"].get<double>() << "  " << t["seed"] << "  "
              << std::setprecision(3) << t["particle_steps"].get<double>();
    if (t.contains("status")) std::cout << "  " << t["status"].get<std::string>();
    std::cout << "\n";
  }
}

}  // namespace

void add_plan_command(CLI::App& app) {
  auto o = std::make_shared<PlanOptions>();
  auto* c = app.add_subcommand("plan", "Validate a campaign spec and print its axes, tasks and cost, running nothing");
  c->add_option("spec", o->spec, "campaign spec (JSON)")->required();
  c->add_option("--db", o->db, "a catalog of this campaign: which tasks it holds already, the rate it ran at")
      ->check(CLI::ExistingFile);
  c->add_flag("--tasks", o->tasks, "list every task");
  c->add_flag("--json", o->json, "all of it (every task included) as one JSON object");
  c->add_option("--rate", o->rate, "particle-steps per second per core for the cost (default: measured in --db, "
                                   "else the reference scene's)")
      ->check(CLI::PositiveNumber);
  c->callback([o] {
    const json j = plan_json(*o);
    if (o->json)
      std::cout << j.dump(1) << "\n";
    else
      print_plan(j, read_campaign(o->spec), o->tasks);
  });
}

}  // namespace jamfarm::app
