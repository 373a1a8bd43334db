// jamfarm run / resume / merge: a campaign farmed into its catalog (over
// OpenMP threads, or MPI ranks), stopped on a signal, resumed.
#include <atomic>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "jamfarm_commit.hpp"
#include "aggregator/line.hpp"
#include "app/commands.hpp"
#include "catalog/catalog.hpp"
#include "catalog/merge.hpp"
#include "catalog/slim.hpp"
#include "catalog/snapshot.hpp"
#include "catalog/writer_lock.hpp"
#include "scheduler/farm.hpp"
#include "scheduler/mpi_launch.hpp"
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

// What `run` and `resume` are asked, beyond the spec and the catalog.
struct FarmArgs {
  std::string db;
  int threads = 0;
  bool retry_failed = false;
  std::string shard;             // "i/n"; empty: all of it (resume: the catalog's own)
  std::string calibration_from;  // run only
  bool quiet = false;            // no progress lines, only the summary and errors
  double progress_interval = 30;  // seconds between progress lines in a log
};

void add_farm_options(CLI::App* c, FarmArgs& a) {
  c->add_option("--threads", a.threads, "OpenMP threads (default: all cores; under MPI: tasks at once per worker "
                                        "rank, default 1)")->check(CLI::NonNegativeNumber);
  c->add_flag("--retry-failed", a.retry_failed, "run the failed tasks again too");
  c->add_flag("--quiet", a.quiet, "no progress lines: only the summary at the end, and errors");
  c->add_option("--progress", a.progress_interval,
                "seconds between progress lines when stderr is not a terminal (a log, Slurm, nohup)")
      ->capture_default_str()->check(CLI::PositiveNumber);
}

// Runs a validated campaign into its catalog (over MPI ranks when launched so),
// reports, and says how to go on.
void farm(const CampaignSpec& spec, const FarmArgs& a, const Shard& shard) {
  if (spec.adaptive && shard.count > 1)
    throw std::invalid_argument("--shard: an adaptive campaign decides each round from all of its outcomes, so it "
                                "cannot be split into shards: run it whole (over MPI ranks: mpirun ... jamfarm run)");
  const std::string& db = a.db;
  install_signal_handlers();
  FarmOptions o;
  o.threads = a.threads;
  o.retry_failed = a.retry_failed;
  o.progress = !a.quiet;
  o.progress_interval = a.progress_interval;
  o.host = host_name();
  o.code_version = JAMFARM_VERSION " " JAMFARM_COMMIT;
  o.shard = shard;
  o.stop = &g_stop;
  o.calibration_from = a.calibration_from;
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
  std::cerr << "jamfarm: " << r.new_tasks << " new tasks; " << (r.stopped ? "of " : "ran ") << r.total
            << (r.stopped ? " to run: " : ": ") << r.done << " done, " << r.failed << " failed";
  if (r.interrupted || r.skipped)
    std::cerr << ", " << r.interrupted << " stopped mid-run (resume continues them), " << r.skipped << " not started";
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
                << (l.ok ? l.estimate() +
                               (l.met() ? " (target met)" : " (target " + fixed_text(l.precision, 4) + " not met)")
                         : "not located (" + l.note + ")")
                << "\n";
  }
  if (r.failed) {
    std::cerr << "jamfarm: " << r.failed << " tasks failed; see why with: jamfarm status --db " << db << "\n";
    throw TasksFailed();
  }
}

void run(const std::string& file, const FarmArgs& a) {
  const Shard s = a.shard.empty() ? Shard{} : parse_shard(a.shard);
  farm(read_campaign(file), a, s);  // validated before the catalog is opened
}

// The stored spec and shard of a catalog; over MPI, rank 0 reads them for all.
void resume(const FarmArgs& a) {
  std::string spec_text, shard;
  if (!mpi_farm() || mpi_rank() == 0) {
    Catalog catalog(a.db, Catalog::Access::read_only);
    auto s = catalog.latest_spec();
    if (!s) throw std::runtime_error(a.db + ": holds no campaign yet: run one with jamfarm run SPEC --db " + a.db);
    spec_text = *s;
    shard = catalog.shard();
  }
#ifdef JAMFARM_HAVE_MPI
  if (mpi_farm()) {
    spec_text = g_mpi->broadcast(spec_text);
    shard = g_mpi->broadcast(shard);
  }
#endif
  farm(parse_campaign(nlohmann::json::parse(spec_text), a.db + " (stored spec)", SpecOrigin::stored), a,
       parse_shard(shard));
}

void merge(const std::string& into, const std::vector<std::string>& sources) {
  for (const auto& source : sources)
    if (std::filesystem::exists(source) && std::filesystem::exists(into) && std::filesystem::equivalent(source, into))
      throw std::invalid_argument(source + ": is the target itself");
  check_mergeable(into, sources);  // before the target is created or touched
  const WriterLock lock(into);
  Catalog target(into, Catalog::Access::read_write);
  std::size_t conflicts = 0;
  for (const auto& source : sources) {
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

}  // namespace

void add_campaign_commands(CLI::App& app, const mpi::Session* mpi_session) {
  g_mpi = mpi_session;
  add_plan_command(app);
  {
    auto file = std::make_shared<std::string>();
    auto a = std::make_shared<FarmArgs>();
    auto* c = app.add_subcommand("run", "Run a campaign into a catalog (resuming what it already holds); over MPI "
                                        "ranks under mpirun/srun");
    c->add_option("spec", *file, "campaign spec (JSON)")->required();
    c->add_option("--db", a->db, "catalog file (SQLite; created if missing)")->required();
    add_farm_options(c, *a);
    c->add_option("--shard", a->shard, "run only the hash-based share i/n of the tasks (0 <= i < n), into its own --db; "
                                       "combine with jamfarm merge");
    c->add_option("--calibration-from", a->calibration_from,
                  "take the phi calibration from this catalog when it holds one of the same set-up (geometry, model, "
                  "preparation, calibration spec): no recalibration")
        ->check(CLI::ExistingFile);
    c->callback([=] { run(*file, *a); });
  }
  {
    auto a = std::make_shared<FarmArgs>();
    auto* c = app.add_subcommand("resume", "Continue the campaign a catalog holds");
    c->add_option("--db", a->db, "catalog file")->required()->check(CLI::ExistingFile);
    add_farm_options(c, *a);
    c->callback([=] { resume(*a); });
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
    auto out = std::make_shared<std::string>();
    auto all_series = std::make_shared<bool>(false);
    auto series_points = std::make_shared<int>(kSlimSeriesPoints);
    auto drop_checkpoints = std::make_shared<bool>(false);
    auto* c = app.add_subcommand("slim", "A small copy of a catalog to commit or send: every outcome kept, the packing "
                                         "scenes (prepared again when needed) and finished tasks' checkpoints dropped "
                                         "except those of runs stopped mid-way, the time series export draws kept "
                                         "(to 6 digits, at most --series-points samples); it resumes and exports the "
                                         "same tables as the original");
    c->add_flag("--all-series", *all_series, "keep every run's time series (to 6 digits)");
    c->add_flag("--drop-checkpoints", *drop_checkpoints,
                "drop the checkpoints of runs stopped mid-way too (a smaller copy; resume runs them again from the "
                "start, to the same outcomes)");
    c->add_option("--series-points", *series_points, "samples kept of each series: every k-th and the last (0: all)")
        ->capture_default_str()
        ->check(CLI::NonNegativeNumber);
    c->add_option("--db", *db, "catalog file (only read; a farm may be writing it)")->required()->check(CLI::ExistingFile);
    c->add_option("--out", *out, "the copy (a new file)")->required();
    c->callback([=] {
      const SlimReport r = slim_copy(*db, *out, *all_series, *series_points, *drop_checkpoints);
      std::cout << *out << ": " << r.bytes_after / 1024 << " KiB (from " << r.bytes_before / 1024 << " KiB): "
                << r.packings_dropped << " packing scenes and " << r.checkpoints_dropped
                << (*drop_checkpoints ? " checkpoints dropped, " : " checkpoints of finished tasks dropped, ")
                << r.series_dropped
                << " time series that export does not draw dropped, " << r.series_rounded << " kept to 6 digits ("
                << r.series_decimated << " cut to " << *series_points << " samples)\n";
    });
  }
  {
    auto db = std::make_shared<std::string>();
    auto to = std::make_shared<std::string>();
    auto* c = app.add_subcommand("snapshot", "A checked copy of a catalog, taken while a farm may write it, put in "
                                             "place of the previous one (kept as .prev): node-local catalog to shared "
                                             "storage (docs/cluster.md)");
    c->add_option("--db", *db, "catalog file (only read)")->required()->check(CLI::ExistingFile);
    c->add_option("--to", *to, "the snapshot (replaced only once the new copy is checked)")->required();
    c->callback([=] {
      const SnapshotReport r = snapshot_catalog(*db, *to);
      std::cout << *to << ": " << r.bytes / 1024 << " KiB, checked" << (r.replaced ? "; the previous one is " + *to + ".prev" : "")
                << "\n";
    });
  }
  add_status_command(app);
  add_query_command(app);
  add_export_command(app);
}

}  // namespace jamfarm::app
