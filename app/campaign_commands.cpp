// jamfarm plan / run / resume / status / query: campaigns and their catalog.
#include <atomic>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <numbers>

#include "jamfarm_commit.hpp"
#include "app/commands.hpp"
#include "aggregator/export.hpp"
#include "catalog/catalog.hpp"
#include "catalog/merge.hpp"
#include "catalog/writer_lock.hpp"
#include "scheduler/farm.hpp"
#include "scheduler/mpi_launch.hpp"
#include "scheduler/tasks.hpp"
#ifdef JAMFARM_HAVE_MPI
#include "scheduler/mpi_farm.hpp"
#endif

namespace jamfarm::app {

namespace {

// Process-wide state of the program (not of the library): a signal asked the
// farm to stop, and the MPI session below.
std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) { g_stop.store(true); }

void install_signal_handlers() {
  struct sigaction sa;
  std::memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_signal;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  sigaction(SIGUSR1, &sa, nullptr);  // what Slurm sends ahead of the end of an allocation (--signal)
}

const mpi::Session* g_mpi = nullptr;  // set by main when an MPI launcher started us
#ifdef JAMFARM_HAVE_MPI
bool mpi_farm() { return g_mpi && g_mpi->size() > 1; }
int mpi_rank() { return g_mpi ? g_mpi->rank() : 0; }
#else
bool mpi_farm() { return false; }
int mpi_rank() { return 0; }
#endif

// Engine throughput assumed by `plan` (particle-steps per second per core,
// measured on the reference scene: bench/README.md).
constexpr double kRate = 1.2e7;

// What an adaptive spec asks for, and that the counts above are its first round.
void print_adaptive_plan(const AdaptiveSpec& a) {
  std::cout << "  adaptive: the above is round 0 (phi";
  for (double x : initial_phi(a)) std::cout << " " << x;
  std::cout << "); later rounds of at most " << a.round_tasks << " tasks, at most " << a.max_rounds
            << " of them, proposed from the finished runs (docs/adaptive.md)\n";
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

void plan(const std::string& file) {
  const CampaignSpec spec = read_campaign(file);
  const TaskPlan p = plan_tasks(spec, spec.phi_mode == CampaignSpec::PhiMode::fixed ? spec.dV : 0.0);
  double cost = 0;
  std::map<std::string, int> by_protocol;
  for (const auto& t : p.tasks) {
    cost += task_cost(parse_campaign(nlohmann::json::parse(t.params), "task", SpecOrigin::stored));
    ++by_protocol[t.protocol];
  }
  const double grains = 0.64 * spec.geometry.volume() / (std::numbers::pi / 6);
  const double prep = static_cast<double>(p.packings.size()) * grains * 1.2e5;  // ~1.2e5 steps each
  std::cout << "campaign \"" << spec.name << "\" (" << file << ")\n"
            << "  " << spec.points().size() << " points (phi x sigma x mu" << (spec.zip ? ", zipped" : "") << ") x "
            << spec.seeds.size() << " seeds\n"
            << "  " << p.tasks.size() << " tasks:";
  for (const auto& [k, v] : by_protocol) std::cout << " " << v << " " << k;
  std::cout << "\n  " << p.packings.size() << " prepared packings (shared by the sigma and mu of a phi and seed)\n";
  if (spec.phi_mode == CampaignSpec::PhiMode::calibrate)
    std::cout << "  plus the phi calibration (once per geometry: ~10 preparations x " << spec.calibration.seeds.size()
              << " seeds)\n";
  std::cout << std::setprecision(3) << "  cost: at most " << cost + prep << " particle-steps, ~"
            << (cost + prep) / kRate / 3600 << " core-hours at " << kRate
            << " particle-steps/s (runs that jam or converge stop earlier)\n";
  if (spec.adaptive) print_adaptive_plan(*spec.adaptive);
}

// Runs a validated campaign into its catalog (over MPI ranks when launched so),
// reports, and says how to go on.
void farm(const CampaignSpec& spec, const std::string& db, int threads, bool retry_failed, const Shard& shard,
          const std::string& calibration_from = "") {
  if (spec.adaptive && shard.count > 1)
    throw std::invalid_argument("--shard: an adaptive campaign decides each round from all of its outcomes, so it "
                                "cannot be split into shards: run it whole (over MPI ranks: mpirun ... jamfarm run)");
  install_signal_handlers();
  FarmOptions o;
  o.threads = threads;
  o.retry_failed = retry_failed;
  o.progress = true;
  o.host = host_name();
  o.code_version = JAMFARM_VERSION " " JAMFARM_COMMIT;
  o.shard = shard;
  o.stop = &g_stop;
  o.calibration_from = calibration_from;
  FarmReport r;
  if (mpi_farm()) {
#ifdef JAMFARM_HAVE_MPI
    r = mpi::run_campaign(*g_mpi, spec, db, o);
    if (mpi_rank() != 0) return;  // rank 0 reports
#endif
  } else {
    const WriterLock lock(db);
    Catalog catalog(db, Catalog::Access::read_write);
    r = run_campaign(spec, catalog, o);
  }
  std::cerr << "jamfarm: " << r.new_tasks << " new tasks; ran " << r.total << ": " << r.done << " done, " << r.failed
            << " failed";
  if (r.interrupted || r.skipped) std::cerr << ", " << r.interrupted << " checkpointed, " << r.skipped << " not started";
  std::cerr << "\n";
  if (r.stopped) {
    std::cerr << "jamfarm: stopped on request; everything finished is stored. Resume with:\n  jamfarm resume --db "
              << db << "\n";
    throw Interrupted();
  }
  if (spec.adaptive) {
    std::cerr << "jamfarm: adaptive: " << r.rounds << " rounds after the first; "
              << (r.adaptive_stop.empty() ? std::string("not finished") : r.adaptive_stop) << "\n";
    for (const auto& l : r.lines)
      std::cerr << "jamfarm:   sigma " << l.sigma << " mu " << l.mu << " " << line_name(l.line) << ": "
                << (l.ok ? std::to_string(l.phi_c) + " +- " + std::to_string(l.error) +
                               (l.met() ? " (target met)" : " (target " + std::to_string(l.precision) + " not met)")
                         : "not located (" + l.note + ")")
                << "\n";
  }
  if (r.failed) {
    std::cerr << "jamfarm: " << r.failed << " tasks failed; see why with: jamfarm status --db " << db << "\n";
    throw TasksFailed();
  }
}

void run(const std::string& file, const std::string& db, int threads, bool retry_failed, const std::string& shard,
         const std::string& calibration_from) {
  const Shard s = shard.empty() ? Shard{} : parse_shard(shard);
  farm(read_campaign(file), db, threads, retry_failed, s, calibration_from);  // validated before the catalog is opened
}

// The stored spec and shard of a catalog; over MPI, rank 0 reads them for all.
void resume(const std::string& db, int threads, bool retry_failed) {
  std::string spec_text, shard;
  if (!mpi_farm() || mpi_rank() == 0) {
    Catalog catalog(db, Catalog::Access::read_only);
    auto s = catalog.latest_spec();
    if (!s) throw std::runtime_error(db + ": holds no campaign yet: run one with jamfarm run SPEC --db " + db);
    spec_text = *s;
    shard = catalog.shard();
  }
#ifdef JAMFARM_HAVE_MPI
  if (mpi_farm()) {
    spec_text = g_mpi->broadcast(spec_text);
    shard = g_mpi->broadcast(shard);
  }
#endif
  farm(parse_campaign(nlohmann::json::parse(spec_text), db + " (stored spec)", SpecOrigin::stored), db, threads, retry_failed,
       parse_shard(shard));
}

void merge(const std::string& into, const std::vector<std::string>& sources) {
  const WriterLock lock(into);
  Catalog target(into, Catalog::Access::read_write);
  std::size_t conflicts = 0;
  for (const auto& source : sources) {
    if (std::filesystem::exists(source) && std::filesystem::exists(into) &&
        std::filesystem::equivalent(source, into))
      throw std::invalid_argument(source + ": is the target itself");
    const MergeReport r = merge_catalog(target, source);
    std::cout << source << ": " << r.added << " tasks added, " << r.completed << " completed, " << r.checkpoints
              << " later checkpoints, " << r.unchanged << " already there, " << r.conflicts.size() << " conflicts\n";
    for (const auto& c : r.conflicts) std::cout << "  conflict: " << c << "\n";
    conflicts += r.conflicts.size();
  }
  if (conflicts)
    throw std::runtime_error(std::to_string(conflicts) +
                             " conflicting outcomes (listed above; the target's were kept): the shards were run by "
                             "different code or settings");
}

// An adaptive campaign: the rounds, the estimates, what the next round adds.
void print_adaptive_status(Catalog& catalog, int round) {
  const auto spec_text = catalog.latest_spec();
  if (!spec_text) return;
  const CampaignSpec spec = parse_campaign(nlohmann::json::parse(*spec_text), "stored spec", SpecOrigin::stored);
  if (!spec.adaptive) return;
  std::map<int, std::pair<int, int>> by_round;  // round -> (tasks, finished)
  for (const auto& t : catalog.round_tasks()) {
    auto& [n, finished] = by_round[t.round];
    ++n;
    finished += t.status == "done" || t.status == "failed";
  }
  std::cout << "adaptive rounds:";
  for (const auto& [r, c] : by_round) std::cout << " " << r << " (" << c.second << "/" << c.first << " finished)";
  std::cout << "\n";
  const bool complete = by_round.count(round) && by_round[round].second == by_round[round].first;
  const RoundPlan next = next_round(spec, catalog);
  std::cout << "  the lines from the finished runs:\n";
  for (const auto& l : next.lines) {
    std::cout << "    sigma " << l.sigma << " mu " << l.mu << " " << line_name(l.line) << ": ";
    if (l.ok)
      std::cout << std::setprecision(4) << l.phi_c << " +- " << l.error << (l.met() ? " (met" : " (target")
                << " +-" << l.precision << ")\n";
    else
      std::cout << "not located (" << l.note << ")\n";
  }
  if (!complete) {
    std::cout << "  round " << round << " is still running; its results decide round " << round + 1 << "\n";
  } else if (next.stop != RoundPlan::Stop::none) {
    std::cout << "  finished: " << to_string(next.stop) << ": " << next.stop_text << "\n";
  } else {
    std::map<std::string, int> reasons;
    for (const auto& p : next.proposals) ++reasons[p.reason];
    std::cout << "  round " << next.round << " would add " << next.proposals.size() << " runs (jamfarm resume):\n";
    for (const auto& [why, n] : reasons) std::cout << "    " << n << " x " << why << "\n";
  }
}

void status(const std::string& db) {
  Catalog catalog(db, Catalog::Access::read_only);
  const auto name = catalog.campaign_name();
  std::cout << db << ": campaign \"" << name.value_or("?") << "\"\n";
  std::map<std::string, std::int64_t> total;
  std::cout << "  sigma       mu      pending running done failed\n";
  std::map<std::pair<double, double>, std::map<std::string, std::int64_t>> rows;
  for (const auto& c : catalog.status_counts()) {
    rows[{c.sigma, c.mu}][c.status] += c.count;
    total[c.status] += c.count;
  }
  for (const auto& [k, m] : rows) {
    auto g = [&](const char* s) { return m.count(s) ? m.at(s) : 0; };
    std::cout << "  " << std::setw(10) << k.first << "  " << std::setw(6) << k.second << "  " << std::setw(7)
              << g("pending") << " " << std::setw(7) << g("running") << " " << std::setw(4) << g("done") << " "
              << std::setw(6) << g("failed") << "\n";
  }
  std::cout << "  total: " << total["pending"] << " pending, " << total["running"] << " running, " << total["done"]
            << " done, " << total["failed"] << " failed\n";
  for (const auto& c : catalog.calibrations()) {
    // dV exactly as stored: give it to "fixed" mode (or run-one --dv) to reuse it.
    std::cout << "  phi calibration: N_max " << c["n_max"] << " (nominal phi " << c["phi_nominal_max"] << "), dV "
              << c["dV"].dump() << " D^3, criterion " << c.value("criterion", "all_seeds");
    if (c.contains("seed_n_max")) std::cout << ", each seed's N_max " << c["seed_n_max"].dump();
    std::cout << "\n";
  }
  const auto writer = WriterLock::holder(db);
  if (writer)
    std::cout << "  being written by " << *writer << "\n";
  else if (total["running"] > 0)
    std::cout << "  the " << total["running"] << " running tasks are stale: the process that ran them is gone "
              << "(stopped or killed); jamfarm resume --db " << db << " runs them again (from their checkpoints)\n";
  if (auto round = catalog.last_round()) print_adaptive_status(catalog, *round);
  bool header = false;
  for (const auto& t : catalog.tasks())
    if (t.status == "failed") {
      if (!header) std::cout << "failures:\n";
      header = true;
      std::cout << "  task " << t.id << " (" << t.protocol << ", phi " << t.phi << ", sigma " << t.sigma << ", mu "
                << t.mu << ", seed " << t.seed << ", attempts " << t.attempts << "): " << t.error << "\n";
    }
}

std::string csv_escape(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string o = "\"";
  for (char c : s) o += c == '"' ? std::string("\"\"") : std::string(1, c);
  return o + "\"";
}

void query(const std::string& db, const std::string& where, const std::vector<std::string>& columns,
           const std::string& format) {
  Catalog catalog(db, Catalog::Access::read_only);
  std::string cols = "task, protocol, phi, sigma, mu, seed, regime, v_s, v_s_err, eta, t_jam, censored, displacement, "
                     "slip, G, Z, P, ordered, stop_reason";
  if (!columns.empty()) {
    cols.clear();
    for (const auto& c : columns) {
      for (char ch : c)
        if (!(std::isalnum(static_cast<unsigned char>(ch)) || ch == '_'))
          throw std::invalid_argument("--columns: \"" + c + "\" is not a column name (see docs/catalog.md)");
      cols += (cols.empty() ? "" : ", ") + c;
    }
  }
  if (where.find(';') != std::string::npos)
    throw std::invalid_argument("--where: one SQL condition on the results, without ';'");
  {
    // A condition on the results view's rows, not a way into the rest of the
    // file: no subqueries, no compound SELECTs.
    std::string lower = " " + where + " ";
    for (char& c : lower) c = static_cast<char>(std::isalnum(static_cast<unsigned char>(c)) || c == '_' ? std::tolower(c) : ' ');
    for (const char* word : {" select ", " union ", " with ", " pragma ", " attach "})
      if (lower.find(word) != std::string::npos)
        throw std::invalid_argument(std::string("--where: a condition on the results columns only (no") + word +
                                    "clause); for anything else, sqlite3 " + db + " (docs/catalog.md)");
  }
  const std::string sqltext = "SELECT " + cols + " FROM results" + (where.empty() ? "" : " WHERE " + where) +
                              " ORDER BY sigma, mu, phi, protocol, seed";
  std::optional<sql::Statement> prepared;
  try {
    prepared.emplace(catalog.db(), sqltext);
  } catch (const sql::SqliteError& e) {
    // Name the columns there are (the results view, docs/catalog.md).
    std::string valid;
    sql::Statement info(catalog.db(), "SELECT name FROM pragma_table_info('results')");
    while (info.step()) valid += (valid.empty() ? "" : ", ") + info.text(0);
    throw std::invalid_argument(std::string("query: ") + e.what() + " (the results columns: " + valid + ")");
  }
  sql::Statement& q = *prepared;
  std::vector<std::vector<std::string>> rows;
  nlohmann::json js = nlohmann::json::array();
  std::vector<std::string> names;
  for (int i = 0; i < q.columns(); ++i) names.push_back(q.column_name(i));
  while (q.step()) {
    std::vector<std::string> row;
    nlohmann::json obj;
    for (int i = 0; i < q.columns(); ++i) {
      std::string v;
      switch (q.column_type(i)) {
        case SQLITE_NULL: v = ""; obj[names[i]] = nullptr; break;
        case SQLITE_INTEGER: v = std::to_string(q.integer(i)); obj[names[i]] = q.integer(i); break;
        case SQLITE_FLOAT: {
          std::ostringstream os;
          os << std::setprecision(6) << q.real(i);
          v = os.str();
          obj[names[i]] = q.real(i);
          break;
        }
        default: v = q.text(i); obj[names[i]] = v;
      }
      row.push_back(v);
    }
    rows.push_back(row);
    js.push_back(obj);
  }
  if (format == "json") {
    std::cout << js.dump(1) << "\n";
  } else if (format == "csv") {
    for (std::size_t i = 0; i < names.size(); ++i) std::cout << (i ? "," : "") << csv_escape(names[i]);
    std::cout << "\n";
    for (const auto& r : rows) {
      for (std::size_t i = 0; i < r.size(); ++i) std::cout << (i ? "," : "") << csv_escape(r[i]);
      std::cout << "\n";
    }
  } else {
    std::vector<std::size_t> w(names.size());
    for (std::size_t i = 0; i < names.size(); ++i) w[i] = names[i].size();
    for (const auto& r : rows)
      for (std::size_t i = 0; i < r.size(); ++i) w[i] = std::max(w[i], r[i].size());
    for (std::size_t i = 0; i < names.size(); ++i) std::cout << std::left << std::setw(static_cast<int>(w[i]) + 2) << names[i];
    std::cout << "\n";
    for (const auto& r : rows) {
      for (std::size_t i = 0; i < r.size(); ++i) std::cout << std::left << std::setw(static_cast<int>(w[i]) + 2) << r[i];
      std::cout << "\n";
    }
    std::cout << rows.size() << " rows\n";
  }
}

void export_command(const std::string& db, const std::string& out, int bootstrap, bool include_ordered, bool plots) {
  Catalog catalog(db, Catalog::Access::read_only);
  ExportOptions o;
  o.lines.bootstrap = bootstrap;
  o.lines.aggregate.include_ordered = include_ordered;
  o.plots = plots;
  const ExportReport r = export_phase_diagram(catalog, out, o);
  std::cout << "phase diagram of " << db << " (" << r.points.size() << " points):\n";
  for (const auto& l : r.lines) {
    std::cout << "  sigma " << l.sigma << ", mu " << l.mu << ":\n";
    for (const LineFit* f : {&l.j1, &l.j2, &l.j3}) {
      std::cout << "    " << f->line << ": ";
      if (!f->ok) {
        std::cout << "not determined (" << f->reason << ")\n";
        continue;
      }
      std::cout << f->phi_c << " +- " << f->phi_c_err;
      if (f->method != "inflection")
        std::cout << ", " << (f->line == "phi_J1" ? "alpha " : f->line == "phi_J2" ? "gamma " : "beta ") << f->exponent
                  << " +- " << f->exponent_err << " (chi2/dof " << f->chi2_dof << ", " << f->points << " points"
                  << (f->at_bound ? "; held at the bracket's end " + std::to_string(*f->bound) : std::string()) << ")";
      else
        std::cout << " (" << f->method << ")";
      std::cout << "\n";
    }
  }
  if (!r.missing.empty()) {
    std::cout << "missing:\n";
    for (const auto& m : r.missing) std::cout << "  " << m << "\n";
  }
  std::cout << "wrote " << r.files.size() << " files to " << out << "\n";
}

}  // namespace

void add_campaign_commands(CLI::App& app, const mpi::Session* mpi_session) {
  g_mpi = mpi_session;
  {
    auto db = std::make_shared<std::string>();
    auto out = std::make_shared<std::string>();
    auto bootstrap = std::make_shared<int>(200);
    auto ordered = std::make_shared<bool>(false);
    auto no_plots = std::make_shared<bool>(false);
    auto* c = app.add_subcommand("export", "The phase diagram from a catalog: tables (CSV, JSON) and plots");
    c->add_option("--db", *db, "catalog file")->required()->check(CLI::ExistingFile);
    c->add_option("--out", *out, "output directory")->required();
    c->add_option("--bootstrap", *bootstrap, "bootstrap replicas for the errors")->capture_default_str()->check(CLI::PositiveNumber);
    c->add_flag("--include-ordered", *ordered, "keep the runs flagged ordered (Q6) in the statistics");
    c->add_flag("--no-plots", *no_plots, "tables only");
    c->callback([=] { export_command(*db, *out, *bootstrap, *ordered, !*no_plots); });
  }
  {
    auto file = std::make_shared<std::string>();
    auto* c = app.add_subcommand("plan", "Validate a campaign spec and print its tasks and cost, running nothing");
    c->add_option("spec", *file, "campaign spec (JSON)")->required();
    c->callback([file] { plan(*file); });
  }
  {
    auto file = std::make_shared<std::string>();
    auto db = std::make_shared<std::string>();
    auto threads = std::make_shared<int>(0);
    auto retry = std::make_shared<bool>(false);
    auto shard = std::make_shared<std::string>();
    auto* c = app.add_subcommand("run", "Run a campaign into a catalog (resuming what it already holds); over MPI "
                                        "ranks under mpirun/srun");
    c->add_option("spec", *file, "campaign spec (JSON)")->required();
    c->add_option("--db", *db, "catalog file (SQLite; created if missing)")->required();
    c->add_option("--threads", *threads, "OpenMP threads (default: all cores; under MPI: tasks at once per worker "
                                         "rank, default 1)")->check(CLI::NonNegativeNumber);
    c->add_flag("--retry-failed", *retry, "run the failed tasks again too");
    c->add_option("--shard", *shard, "run only the hash-based share i/n of the tasks (0 <= i < n), into its own --db; "
                                     "combine with jamfarm merge");
    auto from = std::make_shared<std::string>();
    c->add_option("--calibration-from", *from,
                  "take the phi calibration from this catalog when it holds one of the same set-up (geometry, model, "
                  "preparation, calibration spec): no recalibration")
        ->check(CLI::ExistingFile);
    c->callback([=] { run(*file, *db, *threads, *retry, *shard, *from); });
  }
  {
    auto db = std::make_shared<std::string>();
    auto threads = std::make_shared<int>(0);
    auto retry = std::make_shared<bool>(false);
    auto* c = app.add_subcommand("resume", "Continue the campaign a catalog holds");
    c->add_option("--db", *db, "catalog file")->required()->check(CLI::ExistingFile);
    c->add_option("--threads", *threads, "OpenMP threads")->check(CLI::NonNegativeNumber);
    c->add_flag("--retry-failed", *retry, "run the failed tasks again too");
    c->callback([=] { resume(*db, *threads, *retry); });
  }
  {
    auto into = std::make_shared<std::string>();
    auto sources = std::make_shared<std::vector<std::string>>();
    auto* c = app.add_subcommand("merge", "Combine catalogs of one campaign (e.g. shards) into one; safe to re-run");
    c->add_option("--into", *into, "target catalog (created if missing)")->required();
    c->add_option("sources", *sources, "catalogs to merge in")->required()->check(CLI::ExistingFile);
    c->callback([=] { merge(*into, *sources); });
  }
  {
    auto db = std::make_shared<std::string>();
    auto* c = app.add_subcommand("status", "Task counts by status and by (sigma, mu), failures with reasons");
    c->add_option("--db", *db, "catalog file")->required()->check(CLI::ExistingFile);
    c->callback([db] { status(*db); });
  }
  {
    auto db = std::make_shared<std::string>();
    auto where = std::make_shared<std::string>();
    auto columns = std::make_shared<std::vector<std::string>>();
    auto format = std::make_shared<std::string>("table");
    auto* c = app.add_subcommand("query", "Outcomes joined with their parameters (the results view, docs/catalog.md)");
    c->add_option("--db", *db, "catalog file")->required()->check(CLI::ExistingFile);
    c->add_option("--where", *where, "SQL condition on the results view, e.g. \"phi > 0.62 AND regime = 'flow'\"");
    c->add_option("--columns", *columns, "columns to show")->delimiter(',');
    c->add_option("--format", *format, "table, csv or json")->check(CLI::IsMember({"table", "csv", "json"}));
    c->callback([=] { query(*db, *where, *columns, *format); });
  }
}

}  // namespace jamfarm::app
