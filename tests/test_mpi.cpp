// The MPI farm: `mpirun --oversubscribe -np 3 jamfarm run` gives the OpenMP
// farm's outcomes, stops cleanly on SIGUSR1, and a killed worker loses nothing
// already committed.
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <fstream>
#include <thread>

#include "catalog/catalog_sql.hpp"
#include "tests/farm_fixtures.hpp"

namespace jamfarm {
namespace {

using namespace jamfarm::testing;

std::string mpirun(int ranks, const std::string& args) {
  return std::string("exec ") + MPIEXEC + " --oversubscribe" + (geteuid() == 0 ? " --allow-run-as-root" : "") +
         " -np " + std::to_string(ranks) + " " + JAMFARM_BIN + " " + args;
}

// Long enough (a few seconds of tasks) to be interrupted, checkpointing often.
json long_spec() {
  json s = tiny_spec();
  s["name"] = "tiny-long";
  s["protocols"]["creep"]["T_max"] = 12;
  s["protocols"]["creep"]["watch_for_jam"] = true;
  s["checkpoint_minutes"] = 0.001;
  return s;
}

std::string write_spec(const json& spec, const std::string& name) {
  const std::string f = temp_path(name, ".json");
  std::ofstream(f) << spec.dump();
  return f;
}

const std::map<std::string, std::string>& long_reference() {
  static const auto table = [] {
    const std::string db = temp_db("mpi_ref");
    run_farm(long_spec(), db, 2);
    return outcome_table(db);
  }();
  return table;
}

// What a count(*) query gives on the catalog (0 before it is created).
int count_in(const std::string& db, const std::string& query) {
  if (!fs::exists(db)) return 0;
  try {
    Catalog c(db, Catalog::Access::read_only);
    sql::Statement q(CatalogSql::db(c), query);
    return q.step() ? static_cast<int>(q.integer(0)) : 0;
  } catch (const std::exception&) {
    return 0;  // not created yet
  }
}

// Waits (up to a minute) until the query counts at least `n`.
bool wait_for_count(const std::string& db, const std::string& query, int n) {
  for (int i = 0; i < 600; ++i) {
    if (count_in(db, query) >= n) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  return false;
}
bool wait_for_outcomes(const std::string& db, int n) { return wait_for_count(db, "SELECT count(*) FROM outcomes", n); }

// The pid of MPI rank `rank` among mpirun's children.
pid_t rank_pid(pid_t mpirun_pid, int rank) {
  const std::string want = "OMPI_COMM_WORLD_RANK=" + std::to_string(rank);
  for (const auto& entry : fs::directory_iterator("/proc")) {
    const std::string name = entry.path().filename();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream stat(entry.path() / "stat");
    std::string pid, comm, state;
    pid_t ppid = 0;
    if (!(stat >> pid >> comm >> state >> ppid) || ppid != mpirun_pid) continue;
    std::ifstream env(entry.path() / "environ");
    for (std::string var; std::getline(env, var, '\0');)
      if (var == want) return static_cast<pid_t>(std::stol(name));
  }
  return 0;
}

TEST(MpiFarm, ThreeRanksGiveTheOpenMPFarmsOutcomes) {
  const std::string spec = write_spec(tiny_spec(), "mpi_tiny");
  const std::string omp = temp_db("mpi_omp"), mpi = temp_db("mpi_three");
  run_farm(tiny_spec(), omp, 2);
  ASSERT_EQ(wait_exit(launch(mpirun(3, "run " + spec + " --db " + mpi))), 0);
  EXPECT_EQ(outcome_table(mpi).size(), 8u);
  EXPECT_EQ(outcome_table(mpi), outcome_table(omp));
  // One worker rank running two tasks at once gives them too.
  const std::string threaded = temp_db("mpi_threaded");
  ASSERT_EQ(wait_exit(launch(mpirun(2, "run " + spec + " --db " + threaded + " --threads 2"))), 0);
  EXPECT_EQ(outcome_table(threaded), outcome_table(omp));
  // Running it again under MPI does nothing new.
  ASSERT_EQ(wait_exit(launch(mpirun(3, "run " + spec + " --db " + mpi))), 0);
  Catalog c(mpi, Catalog::Access::read_only);
  for (const auto& t : c.tasks()) EXPECT_EQ(t.attempts, 1);
}

// The tasks in flight whose run has stored a checkpoint.
const char* const kCheckpointedRunning = "SELECT count(*) FROM tasks WHERE status = 'running' AND checkpoint IS NOT NULL";

TEST(MpiFarm, Sigusr1StopsCleanlyAndTheNextAllocationResumes) {
  const std::string spec = write_spec(long_spec(), "mpi_long");
  const std::string db = temp_db("mpi_usr1");
  const auto& reference = long_reference();
  const pid_t pid = launch(mpirun(3, "run " + spec + " --db " + db));
  ASSERT_TRUE(wait_for_outcomes(db, 1));
  // and a creep run in flight, past its packing (its periodic checkpoint is
  // stored): a signal that finds both workers preparing their next packings
  // leaves no run to checkpoint (seen under load, the two workers' first
  // tasks ending together).
  ASSERT_TRUE(wait_for_count(db, kCheckpointedRunning, 1));
  kill(pid, SIGUSR1);  // mpirun forwards it to every rank, as under Slurm's --signal
  EXPECT_EQ(wait_exit(pid), 3);  // stopped on request: the job script knows to resubmit
  EXPECT_EQ(integrity(db), "ok");
  const auto stopped = outcome_table(db);
  EXPECT_LT(stopped.size(), reference.size());
  EXPECT_GE(count_in(db, kCheckpointedRunning), 1) << "the creep runs in flight left checkpoints";
  ASSERT_EQ(wait_exit(launch(mpirun(3, "resume --db " + db))), 0);
  EXPECT_EQ(outcome_table(db), reference);
}

TEST(MpiFarm, AKilledWorkerLosesNothingCommitted) {
  const std::string spec = write_spec(long_spec(), "mpi_kill");
  const std::string db = temp_db("mpi_kill");
  const auto& reference = long_reference();
  const pid_t pid = launch(mpirun(3, "run " + spec + " --db " + db));
  ASSERT_TRUE(wait_for_outcomes(db, 1));
  const pid_t worker = rank_pid(pid, 1);
  ASSERT_GT(worker, 0);
  const auto before = outcome_table(db);
  kill(worker, SIGKILL);
  EXPECT_NE(wait_exit(pid), 0);  // mpirun ends the job
  EXPECT_EQ(integrity(db), "ok");
  const auto after = outcome_table(db);
  for (const auto& [hash, outcome] : before) {
    ASSERT_TRUE(after.count(hash));
    EXPECT_EQ(after.at(hash), outcome);
  }
  // The next run (here the OpenMP farm) retries what was in flight.
  ASSERT_EQ(wait_exit(launch(std::string("exec ") + JAMFARM_BIN + " resume --db " + db + " --threads 2")), 0);
  EXPECT_EQ(outcome_table(db), reference);
}

// Adaptive rounds under MPI: rank 0 decides each round from the catalog, as
// the OpenMP farm does, so both give the same tasks, rounds and outcomes.
TEST(MpiFarm, AdaptiveRoundsGiveTheOpenMPFarmsTasks) {
  json s = tiny_spec();
  s["name"] = "tiny-adaptive";
  s["axes"].erase("phi");
  s["axes"].erase("seeds");
  s["protocols"]["creep"]["watch_for_jam"] = true;
  s["adaptive"] = {{"lines", {"J2"}}, {"precision", 0.002}, {"phi", {{"from", 0.56}, {"to", 0.64}}},
                   {"initial_points", 3}, {"seeds", {{"min", 1}, {"max", 4}}}, {"round_tasks", 4}, {"max_rounds", 2}};
  const std::string spec = write_spec(s, "mpi_adaptive");
  const std::string omp = temp_db("mpi_adaptive_omp"), mpi = temp_db("mpi_adaptive");
  run_farm(s, omp, 2);
  ASSERT_EQ(wait_exit(launch(mpirun(3, "run " + spec + " --db " + mpi))), 0);
  EXPECT_EQ(outcome_table(mpi), outcome_table(omp));
  Catalog a(omp, Catalog::Access::read_only), b(mpi, Catalog::Access::read_only);
  const auto ra = a.round_tasks(), rb = b.round_tasks();
  ASSERT_EQ(ra.size(), rb.size());
  EXPECT_GT(ra.back().round, 0);
  for (std::size_t k = 0; k < ra.size(); ++k) {
    EXPECT_EQ(ra[k].round, rb[k].round);
    EXPECT_EQ(ra[k].reason, rb[k].reason);
  }
}

}  // namespace
}  // namespace jamfarm
