// The task farm and its catalog: reproducible, resumable, crash-safe.
#include <gtest/gtest.h>
#include <omp.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "catalog/catalog_sql.hpp"
#include "test_scenes.hpp"
#include "catalog/catalog.hpp"
#include "engine/preparation.hpp"
#include "protocols/creep.hpp"
#include "protocols/outcome_json.hpp"
#include "scheduler/farm.hpp"
#include "scheduler/task_runner.hpp"
#include "tests/farm_fixtures.hpp"
#include "tests/synthetic_executor.hpp"
#include "catalog/results_query.hpp"
#include "catalog/snapshot.hpp"
#include "catalog/slim.hpp"

namespace jamfarm {
namespace {

using namespace jamfarm::testing;

// Farm options that run tasks with `executor` (the synthetic engine, or a
// stand-in built on it) on `threads` threads.
FarmOptions with_executor(TaskExecutor& executor, int threads = 0) {
  FarmOptions o;
  o.threads = threads;
  o.code_version = "test";
  o.executor = &executor;
  return o;
}

TEST(Farm, OneAndTwoThreadsGiveIdenticalOutcomes) {
  const std::string a = temp_db("t1"), b = temp_db("t2");
  const FarmReport ra = run_farm(tiny_spec(), a, 1);
  const FarmReport rb = run_farm(tiny_spec(), b, 2);
  EXPECT_EQ(ra.done, 8);
  EXPECT_EQ(rb.done, 8);
  EXPECT_EQ(outcome_table(a), outcome_table(b));
  // Running again does nothing: every task is done.
  const FarmReport again = run_farm(tiny_spec(), a, 2);
  EXPECT_EQ(again.total, 0);
  EXPECT_EQ(again.new_tasks, 0);
}

TEST(Farm, ExtendingASpecAddsOnlyTheNewTasks) {
  const std::string db = temp_db("extend");
  run_farm(tiny_spec(), db, 2);
  json more = tiny_spec();
  more["axes"]["seeds"] = 3;
  const FarmReport r = run_farm(more, db, 2);
  EXPECT_EQ(r.new_tasks, 4);  // 2 phi x 1 new seed x 2 protocols
  EXPECT_EQ(r.total, 4);
  EXPECT_EQ(outcome_table(db).size(), 12u);
}


// The tiny campaign in `db`, stopped after its first two tasks finished.
FarmReport run_and_stop_after_two(const std::string& db) {
  Catalog c(db, Catalog::Access::read_write);
  std::atomic<bool> stop{false};
  FarmOptions o;
  o.threads = 1;
  o.code_version = "test";
  o.stop = &stop;
  o.after_task = [&](int finished) { if (finished == 2) stop = true; };
  return run_campaign(parse_campaign(tiny_spec(), "tiny.json"), c, o);
}

// A slim copy of a stopped farm keeps no scene for the tasks not started:
// resumed, it prepares them again, to the same bytes, and ends with the
// outcomes of an uninterrupted run.
TEST(Farm, ASlimCopyOfAStoppedFarmPreparesItsPackingsAgainAndResumesAlike) {
  const std::string db = temp_db("slim_stopped"), slim = temp_db("slim_stopped_copy"), ref = temp_db("slim_ref");
  const FarmReport r = run_and_stop_after_two(db);
  ASSERT_TRUE(r.stopped);
  ASSERT_EQ(r.done, 2);
  const auto scenes = [](const std::string& file) {
    Catalog c(file, Catalog::Access::read_only);
    sql::Statement q(CatalogSql::db(c), "SELECT hash, scene FROM packings WHERE scene <> '' ORDER BY hash");
    std::map<std::string, std::string> out;
    while (q.step()) out[q.text(0)] = q.text(1);
    return out;
  };
  const auto prepared = scenes(db);
  ASSERT_EQ(prepared.size(), 4u);  // 2 phi x 2 seeds, all prepared before the first run
  const SlimReport s = slim_copy(db, slim);
  EXPECT_EQ(s.packings_dropped, 4);
  EXPECT_TRUE(scenes(slim).empty());
  EXPECT_EQ(run_farm(tiny_spec(), slim, 2).done, 6);
  EXPECT_EQ(scenes(slim), prepared);
  run_farm(tiny_spec(), ref, 1);
  EXPECT_EQ(outcome_table(slim), outcome_table(ref));
}
// With drop_checkpoints a slim copy keeps no checkpoint even of a run stopped
// mid-way (here one made by hand, its bytes not even a checkpoint): resumed,
// the copy runs it again from the start and ends like an uninterrupted farm.
TEST(Farm, ASlimCopyCanDropTheCheckpointsOfRunsStoppedMidWay) {
  const std::string db = temp_db("slim_drop"), slim = temp_db("slim_drop_copy"), ref = temp_db("slim_drop_ref");
  ASSERT_TRUE(run_and_stop_after_two(db).stopped);
  {
    Catalog c(db, Catalog::Access::read_write);
    CatalogSql::db(c).exec("UPDATE tasks SET status = 'running', checkpoint = X'00', checkpoint_time = 1 "
                           "WHERE id = (SELECT min(id) FROM tasks WHERE status = 'pending')");
  }
  const auto checkpoints = [](const std::string& file) {
    Catalog c(file, Catalog::Access::read_only);
    sql::Statement q(CatalogSql::db(c), "SELECT count(*) FROM tasks WHERE checkpoint IS NOT NULL");
    q.step();
    return q.integer(0);
  };
  ASSERT_EQ(checkpoints(db), 1);
  const SlimReport s = slim_copy(db, slim, false, kSlimSeriesPoints, /*drop_checkpoints=*/true);
  EXPECT_EQ(s.checkpoints_dropped, 1);
  EXPECT_EQ(s.packings_dropped, 4);  // that run's packing too
  EXPECT_EQ(checkpoints(slim), 0);
  EXPECT_EQ(run_farm(tiny_spec(), slim, 2).failed, 0);
  run_farm(tiny_spec(), ref, 1);
  EXPECT_EQ(outcome_table(slim), outcome_table(ref));
}

// A slim copy keeps each drawn series to at most --series-points samples:
// every k-th and the last, the first and last as they were (to 6 digits);
// the outcomes untouched.
TEST(Farm, ASlimCopyCutsItsSeriesToTheirSamplesKeepingTheEnds) {
  const std::string db = temp_db("slim_series"), slim = temp_db("slim_series_copy");
  run_farm(tiny_spec(), db, 2);
  const auto rows = [](const std::string& file) {
    Catalog c(file, Catalog::Access::read_only);
    sql::Statement q(CatalogSql::db(c), "SELECT task_id, data FROM series ORDER BY task_id");
    std::map<std::int64_t, json> out;
    while (q.step()) out[q.integer(0)] = json::parse(q.text(1))["rows"];
    return out;
  };
  const auto full = rows(db);
  ASSERT_FALSE(full.empty());
  const SlimReport s = slim_copy(db, slim, /*all_series=*/true, /*series_points=*/10);
  EXPECT_GT(s.series_decimated, 0);
  const auto cut = rows(slim);
  ASSERT_EQ(cut.size(), full.size());
  for (const auto& [task, r] : cut) {
    const json& f = full.at(task);
    ASSERT_GT(f.size(), 10u) << task;
    EXPECT_LE(r.size(), 10u) << task;
    EXPECT_GE(r.size(), 6u) << task;
    for (std::size_t c = 0; c < r.front().size(); ++c) {
      EXPECT_NEAR(r.front()[c].get<double>(), f.front()[c].get<double>(), 1e-5 * (1 + std::abs(f.front()[c].get<double>())));
      EXPECT_NEAR(r.back()[c].get<double>(), f.back()[c].get<double>(), 1e-5 * (1 + std::abs(f.back()[c].get<double>())));
    }
  }
  EXPECT_EQ(outcome_table(slim), outcome_table(db));
}

TEST(Catalog, AnotherCampaignIsRefusedAndNothingIsLost) {
  const std::string db = temp_db("other");
  run_farm(tiny_spec(), db, 2);
  const auto before = outcome_table(db);
  json other = tiny_spec();
  other["name"] = "someone else";
  try {
    run_farm(other, db, 2);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("holds campaign \"tiny\""), std::string::npos) << e.what();
  }
  EXPECT_EQ(outcome_table(db), before);
}

TEST(Catalog, NotACatalogOrANewerOneIsAClearError) {
  const std::string junk = temp_db("junk");
  std::ofstream(junk) << "not a database at all, just text that is long enough to be read as a header......";
  EXPECT_THROW(Catalog(junk, Catalog::Access::read_write), std::runtime_error);
  const std::string foreign = temp_db("foreign");
  {
    sql::Db d(foreign, sql::Db::Mode::create);
    d.exec("CREATE TABLE x(a)");
  }
  try {
    Catalog c(foreign, Catalog::Access::read_write);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("not a jamfarm catalog"), std::string::npos) << e.what();
  }
  const std::string newer = temp_db("newer");
  {
    Catalog c(newer, Catalog::Access::read_write);
  }
  {
    sql::Db d(newer, sql::Db::Mode::read_write);
    d.exec("PRAGMA user_version = 99");
  }
  try {
    Catalog c(newer, Catalog::Access::read_write);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("newer jamfarm"), std::string::npos) << e.what();
  }
}

TEST(Catalog, ReadOnlyFileIsAClearErrorAndKeepsItsData) {
  const std::string db = temp_db("ro");
  run_farm(tiny_spec(), db, 2);
  const auto before = outcome_table(db);
  json more = tiny_spec();
  more["axes"]["seeds"] = 3;
  if (geteuid() != 0) {
    chmod(db.c_str(), 0444);
    EXPECT_THROW(run_farm(more, db, 1), std::exception);
    chmod(db.c_str(), 0644);
  } else {
    // root writes through file permissions: make the connection read-only instead.
    Catalog c(db, Catalog::Access::read_write);
    CatalogSql::db(c).exec("PRAGMA query_only = ON");
    FarmOptions o;
    o.code_version = "test";
    try {
      run_campaign(parse_campaign(more, "tiny.json"), c, o);
      FAIL();
    } catch (const sql::SqliteError& e) {
      EXPECT_NE(std::string(e.what()).find(db), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("readonly"), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(outcome_table(db), before);
}

TEST(Catalog, FullDiskFailsTheWriteAndLosesNothingStored) {
  // A full disk, simulated by capping the database's size at what it holds.
  const std::string db = temp_db("full");
  run_farm(tiny_spec(), db, 2);
  const auto before = outcome_table(db);
  {
    Catalog c(db, Catalog::Access::read_write);
    sql::Statement pages(CatalogSql::db(c), "PRAGMA page_count");
    pages.step();
    CatalogSql::db(c).exec("PRAGMA max_page_count = " + std::to_string(pages.integer(0)));
    TaskRecord t;
    t.hash = "x";
    t.params = std::string(1 << 20, 'p');  // a megabyte will not fit
    t.protocol = "creep";
    t.packing_hash = "y";
    try {
      c.add_tasks({t});
      FAIL();
    } catch (const sql::SqliteError& e) {
      EXPECT_NE(std::string(e.what()).find("full"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(db), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(outcome_table(db), before);
  EXPECT_EQ(integrity(db), "ok");
}

TEST(Checkpoint, ResumedCreepRunEqualsTheUninterruptedOneBitForBit) {
  const Box box{5, 5, 3, false};
  Scene s = prepare_packing(box, grains_for_phi(box, 0.62), paper_model(0.1), testing::lattice_plates(), 5).scene;
  CreepSpec spec;
  spec.sigma = 2e-3;
  spec.stop.t_max = 4;
  spec.stop.watch_for_jam = true;
  Engine whole(s);
  const RunOutcome uninterrupted = run_creep(whole, spec);
  // The same run, stopped after 1.5 tau, saved, and continued in new objects.
  std::string bytes;
  {
    Engine e(s);
    CreepRun run(e, spec);
    run.advance(150);
    std::ostringstream os;
    e.save_checkpoint(os);
    run.save(os);
    bytes = os.str();
  }
  std::istringstream is(bytes);
  Engine e = Engine::load_checkpoint(is);
  CreepRun run(e, spec);
  run.load(is);
  while (!run.advance(100)) {
  }
  const RunOutcome resumed = run.finish();
  json a = outcome_to_json(uninterrupted, true), b = outcome_to_json(resumed, true);
  a.erase("wall_seconds");
  b.erase("wall_seconds");
  EXPECT_EQ(a.dump(), b.dump());
  EXPECT_EQ(e.scene().grains.x, whole.scene().grains.x);
}

TEST(Checkpoint, OneFromAnotherVersionRestartsTheRunFromItsPacking) {
  const std::string db = temp_db("oldcheckpoint");
  run_farm(tiny_spec(), db, 2);
  Catalog c(db, Catalog::Access::read_only);
  TaskRecord task;
  for (const auto& t : c.tasks())
    if (t.protocol == "creep") task = t;
  sql::Statement q(CatalogSql::db(c), "SELECT json FROM outcomes WHERE task_id = ?");
  q.bind(1, task.id);
  ASSERT_TRUE(q.step());
  json stored = json::parse(q.text(0));
  // A task checkpoint whose engine part was written by an older format.
  const std::string old = std::string("JFTASK01") + "JFCKPT01" + std::string(64, '\x7f');
  const TaskResult r = run_task({task, *c.packing(task.packing_hash), old}, [](const std::string&, double) {}, nullptr);
  ASSERT_FALSE(r.interrupted);
  json fresh = r.outcome;
  stored.erase("wall_seconds");
  fresh.erase("wall_seconds");
  EXPECT_EQ(fresh.dump(), stored.dump());
  // Anything else is not silently ignored.
  EXPECT_THROW(run_task({task, *c.packing(task.packing_hash), std::string("garbage!")},
                        [](const std::string&, double) {}, nullptr),
               std::runtime_error);
}

// A run stopped and resumed counts the time of every segment its
// checkpoints keep, as its particle-steps count every step: each checkpoint
// adds the wall time since the previous one (a resumed creep run of the
// paper campaign had counted 25 s for its 4e6 steps).
TEST(Catalog, ACheckpointAddsTheRunsTimeSinceThePreviousOne) {
  const std::string db = temp_db("checkpoint_time");
  run_farm(tiny_spec(), db, 1);
  Catalog c(db, Catalog::Access::read_write);
  const double before = c.spent().core_hours;
  const std::int64_t id = c.tasks().front().id;
  c.store_checkpoint(id, "bytes", 1.0, 36.0);
  c.store_checkpoint(id, "bytes", 2.0, 72.0);
  EXPECT_NEAR(c.spent().core_hours - before, 0.03, 1e-12);
}

// kill -9 the farm at several moments, resume, and compare with an
// uninterrupted run.
TEST(Farm, KilledAndResumedEqualsUninterrupted) {
  const std::string spec_file = temp_path("tiny_spec", ".json");
  json spec = tiny_spec();
  spec["checkpoint_minutes"] = 0.001;  // checkpoint every chunk: kills land between and within runs
  std::ofstream(spec_file) << spec.dump();
  const std::string ref = temp_db("ref"), db = temp_db("killed");
  run_farm(spec, ref, 2);
  const std::string bin = JAMFARM_BIN;
  int kills = 0;
  for (int delay_ms : {300, 900, 1700, 2600}) {
    // exec: the shell becomes jamfarm, so the kill reaches it.
    const pid_t pid = launch("exec " + bin + " run " + spec_file + " --db " + db + " --threads 2");
    std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) == 0) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      ++kills;
    }
  }
  ASSERT_EQ(wait_exit(launch("exec " + bin + " resume --db " + db + " --threads 2")), 0);
  EXPECT_GT(kills, 0);
  EXPECT_EQ(outcome_table(db), outcome_table(ref));
  Catalog c(db, Catalog::Access::read_only);
  int attempts = 0, tasks = 0;
  for (const auto& t : c.tasks()) {
    EXPECT_EQ(t.status, "done");
    attempts += t.attempts;
    ++tasks;
  }
  EXPECT_EQ(tasks, 8);
  // Only the tasks in flight at a kill (2 threads) ran again.
  EXPECT_LE(attempts, tasks + 2 * kills);
  EXPECT_EQ(integrity(db), "ok");
  sql::Statement dup(CatalogSql::db(c), "SELECT count(*) FROM outcomes");
  dup.step();
  EXPECT_EQ(dup.integer(0), 8);
}

// A catalog written by the jamfarm before random plates, size dispersity, the
// median calibration and the local order measure (tests/data, made by commit
// 47bdefb from tests/data/catalog-v1-lattice.json): resumed today, its stored
// spec means what it meant, so nothing is recalibrated and no task is new.
TEST(Catalog, OneWrittenBeforeTheLaterFieldsResumesWithNothingNew) {
  const std::string db = temp_db("legacy_v1");
  fs::copy_file(std::string(JAMFARM_SOURCE_DIR) + "/tests/data/catalog-v1-lattice.db", db);
  const std::string bin = JAMFARM_BIN, out = temp_path("legacy_out", ".txt");
  const int status = std::system((bin + " resume --db " + db + " > " + out + " 2>&1").c_str());
  std::ifstream in(out);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(WEXITSTATUS(status), 0) << text;
  EXPECT_NE(text.find("0 new tasks; ran 0"), std::string::npos) << text;
  EXPECT_EQ(text.find("calibrating"), std::string::npos) << text;
  Catalog c(db, Catalog::Access::read_only);
  EXPECT_EQ(c.tasks().size(), 8u);
  EXPECT_EQ(c.calibrations().size(), 1u);
  sql::Statement q(CatalogSql::db(c), "SELECT count(*) FROM campaigns");
  q.step();
  EXPECT_EQ(q.integer(0), 1);  // no new version of the spec either
}

// --threads 1 holds from the start of a farm, before the phi calibration
// (which prepares its seeds in parallel): a campaign sharing the machine
// takes one core from its first second.
TEST(Farm, TheThreadCountHoldsBeforeThePhiCalibration) {
  omp_set_num_threads(2);
  const std::string db = temp_db("threads_first");
  Catalog c(db, Catalog::Access::read_write);
  FarmOptions o;
  o.threads = 1;
  o.code_version = "test";
  plan_farm(parse_campaign(tiny_spec(), "tiny.json"), c, o);
  EXPECT_EQ(omp_get_max_threads(), 1);
}

// --calibration-from: a calibration of the same set-up in another catalog
// is taken as it is; of another set-up, not.
TEST(Farm, ACalibrationOfTheSameSetUpIsReusedFromAnotherCatalog) {
  json spec = tiny_spec();
  spec["phi_calibration"] = {{"mode", "calibrate"}, {"seeds", {1}}};
  spec["axes"]["phi"] = {0.58};
  spec["axes"]["seeds"] = 1;
  spec["protocols"] = {{"cycle", {{"rate", 2e-3}, {"relax_max", 1}}}};
  const std::string a = temp_path("calib_a", ".json"), b = temp_path("calib_b", ".json");
  std::ofstream(a) << spec.dump();
  spec["name"] = "tiny-other";
  std::ofstream(b) << spec.dump();
  const std::string first = temp_db("calib_first"), second = temp_db("calib_second");
  const std::string bin = JAMFARM_BIN, out = temp_path("calib_out", ".txt");
  ASSERT_EQ(WEXITSTATUS(std::system((bin + " run " + a + " --db " + first + " > /dev/null 2>&1").c_str())), 0);
  ASSERT_EQ(WEXITSTATUS(std::system((bin + " run " + b + " --db " + second + " --calibration-from " + first + " > " +
                                     out + " 2>&1").c_str())),
            0);
  std::ifstream in(out);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("phi calibration from " + first), std::string::npos) << text;
  EXPECT_EQ(text.find("calibrating"), std::string::npos) << text;
  Catalog x(first, Catalog::Access::read_only), y(second, Catalog::Access::read_only);
  EXPECT_EQ(x.calibrations().front().dump(), y.calibrations().front().dump());
}

// A stop reaches the runs that cannot checkpoint (stress cycles) within
// seconds: abandoned, they start again on resume, to the same outcome.
TEST(Farm, AStopEndsAStressCycleInSecondsAndResumeRedoesIt) {
  json spec = tiny_spec();
  spec["name"] = "tiny-slow-cycle";
  spec["axes"]["phi"] = {0.58};
  spec["axes"]["seeds"] = 1;
  spec["protocols"] = {{"cycle", {{"rate", 4e-5}, {"relax_max", 1}}}};  // 100 tau of cycle
  const std::string file = temp_path("slow_cycle", ".json");
  std::ofstream(file) << spec.dump();
  const std::string db = temp_db("slow_cycle"), bin = JAMFARM_BIN;
  const pid_t pid = launch("exec " + bin + " run " + file + " --db " + db + " --threads 1");
  for (int i = 0; i < 600 && !fs::exists(db); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));  // inside the cycle
  const auto t0 = std::chrono::steady_clock::now();
  kill(pid, SIGUSR1);
  EXPECT_EQ(wait_exit(pid), 3);
  const double latency = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_LT(latency, 5.0) << "the stop took " << latency << " s";
  EXPECT_EQ(outcome_table(db).size(), 0u);
  ASSERT_EQ(wait_exit(launch("exec " + bin + " resume --db " + db + " --threads 1")), 0);
  const std::string ref = temp_db("slow_cycle_ref");
  run_farm(spec, ref, 1);
  EXPECT_EQ(outcome_table(db), outcome_table(ref));
}

// query: a condition on the results only; a wrong column lists the right ones.
TEST(Query, ConditionsOnTheResultsOnlyAndWrongColumnsListTheValidOnes) {
  const std::string db = temp_db("query");
  run_farm(tiny_spec(), db, 2);
  const std::string bin = JAMFARM_BIN, out = temp_path("query_out", ".txt");
  auto run = [&](const std::string& args, int& status) {
    status = WEXITSTATUS(std::system((bin + " query --db " + db + " " + args + " > " + out + " 2>&1").c_str()));
    std::ifstream in(out);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  };
  int status = 0;
  std::string text = run("--where \"phi > 0.6 AND protocol = 'creep'\" --format csv", status);
  EXPECT_EQ(status, 0) << text;
  EXPECT_NE(text.find("0.64"), std::string::npos) << text;
  text = run("--where \"tjam > 1\"", status);
  EXPECT_EQ(status, 1);
  EXPECT_NE(text.find("no such column: tjam"), std::string::npos) << text;
  EXPECT_NE(text.find("t_jam"), std::string::npos) << text;  // the valid ones, listed
  for (const char* bad : {"\"1=1; DROP TABLE tasks\"", "\"0 UNION SELECT sql FROM sqlite_master\"",
                          "\"phi IN (SELECT phi FROM tasks)\""}) {
    text = run(std::string("--where ") + bad, status);
    EXPECT_EQ(status, 1) << bad << ": " << text;
  }
  Catalog c(db, Catalog::Access::read_only);
  EXPECT_EQ(c.tasks().size(), 8u);
}

TEST(Query, OneThatOutrunsItsTimeLimitIsStopped) {
  const std::string db = temp_db("query_deadline");
  SyntheticExecutor synthetic;
  Catalog c(db, Catalog::Access::read_write);
  const FarmOptions o = with_executor(synthetic);
  json many = tiny_spec();
  many["axes"]["seeds"] = 50;  // 200 runs, microseconds each
  run_campaign(parse_campaign(many, "many.json"), c, o);
  ResultsQuery q;
  q.where = "phi > 0";
  EXPECT_EQ(query_results(c, q).rows.size(), 200u);
  q.time_limit = 0;
  try {
    query_results(c, q);
    FAIL() << "the time limit was not applied";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("stopped after"), std::string::npos) << e.what();
  }
  q.time_limit = 60;  // the connection is usable afterwards
  EXPECT_EQ(query_results(c, q).rows.size(), 200u);
}

TEST(Snapshot, ACheckedCopyReplacesThePreviousOneAndAFailureLeavesItAlone) {
  const std::string db = temp_db("snap_src"), to = temp_db("snap_to");
  for (const char* ext : {".prev", ".tmp"}) fs::remove(to + ext);
  SyntheticExecutor synthetic;
  Catalog c(db, Catalog::Access::read_write);
  const FarmOptions o = with_executor(synthetic);
  json one = tiny_spec();
  one["axes"]["seeds"] = 1;
  run_campaign(parse_campaign(one, "one.json"), c, o);  // the writer stays open, as a farm's would
  EXPECT_FALSE(snapshot_catalog(db, to).replaced);
  EXPECT_EQ(outcome_table(to), outcome_table(db));
  run_campaign(parse_campaign(tiny_spec(), "tiny.json"), c, o);
  EXPECT_TRUE(snapshot_catalog(db, to).replaced);
  EXPECT_EQ(outcome_table(to), outcome_table(db));
  EXPECT_EQ(outcome_table(to).size(), 8u);
  EXPECT_EQ(outcome_table(to + ".prev").size(), 4u);
  {
    Catalog copy(to, Catalog::Access::read_only);
    sql::Statement mode(CatalogSql::db(copy), "PRAGMA journal_mode");
    mode.step();
    EXPECT_EQ(mode.text(0), "delete");  // no WAL on shared storage
  }
  const std::string text = temp_path("snap_text", ".db");
  std::ofstream(text) << "not a catalog";
  EXPECT_THROW(snapshot_catalog(text, to), std::exception);
  EXPECT_EQ(outcome_table(to).size(), 8u);
  EXPECT_FALSE(fs::exists(to + ".tmp"));
}

// One writer per catalog: a second run or resume is refused with the
// holder named, and loses nothing; the lock dies with its holder (kill -9).
TEST(Farm, ASecondWriterIsRefusedAndAKilledHolderLeavesNoLock) {
  const std::string spec_file = temp_path("writer_spec", ".json");
  json spec = tiny_spec();
  spec["protocols"]["creep"]["T_max"] = 12;
  spec["protocols"]["creep"]["watch_for_jam"] = true;
  std::ofstream(spec_file) << spec.dump();
  const std::string db = temp_db("writer"), bin = JAMFARM_BIN;
  const std::string out = temp_path("writer_second", ".txt");
  const pid_t first = launch("exec " + bin + " run " + spec_file + " --db " + db + " --threads 1");
  for (int i = 0; i < 300 && !fs::exists(db + ".lock"); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  for (const char* second : {" run ", " resume "}) {
    const std::string args = std::string(second) == " run " ? " run " + spec_file + " --db " + db : " resume --db " + db;
    const int status = std::system((bin + args + " > " + out + " 2>&1").c_str());
    EXPECT_EQ(WEXITSTATUS(status), 1) << second;
    std::ifstream in(out);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_NE(text.find("is being written by jamfarm pid " + std::to_string(first)), std::string::npos) << text;
  }
  auto status_text = [&] {
    std::system((bin + " status --db " + db + " > " + out + " 2>&1").c_str());
    std::ifstream in(out);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  };
  EXPECT_NE(status_text().find("being written by jamfarm pid " + std::to_string(first)), std::string::npos);
  kill(first, SIGKILL);
  waitpid(first, nullptr, 0);
  // status tells the tasks it left running from live ones.
  const std::string after = status_text();
  EXPECT_EQ(after.find("being written by"), std::string::npos) << after;
  if (after.find(" 0 running") == std::string::npos) {
    EXPECT_NE(after.find("running tasks are stale"), std::string::npos) << after;
    // killed within a second, long before the first checkpoint (every 5 minutes)
    EXPECT_NE(after.find("runs them again (from the start: none has a checkpoint)"), std::string::npos) << after;
  }
  // The lock went with it: resume runs, and the campaign ends complete.
  ASSERT_EQ(wait_exit(launch("exec " + bin + " resume --db " + db + " --threads 2")), 0);
  Catalog c(db, Catalog::Access::read_only);
  for (const auto& t : c.tasks()) EXPECT_EQ(t.status, "done");
  EXPECT_EQ(integrity(db), "ok");
}


// A run whose time series is a megabyte: the write that stores it fails on a
// nearly full disk.
class BloatedSeries : public SyntheticExecutor {
 public:
  TaskResult run(const TaskInput& in, const CheckpointSink& save, const std::atomic<bool>* stop) override {
    TaskResult r = SyntheticExecutor::run(in, save, stop);
    r.series = {{"columns", {"t"}}, {"rows", std::string(1 << 20, 'x')}};
    return r;
  }
};

TEST(Catalog, AFullDiskInsideTheParallelStageIsAnErrorNotAnAbortAndResumeFinishes) {
  const std::string db = temp_db("full_parallel");
  SyntheticExecutor synthetic;
  const CampaignSpec spec = parse_campaign(tiny_spec(), "tiny.json");
  {
    Catalog c(db, Catalog::Access::read_write);
    const FarmOptions o = with_executor(synthetic, 2);
    json two = tiny_spec();
    two["axes"]["seeds"] = 1;
    run_campaign(parse_campaign(two, "tiny.json"), c, o);
  }
  const auto before = outcome_table(db);
  ASSERT_EQ(before.size(), 4u);
  {
    Catalog c(db, Catalog::Access::read_write);
    sql::Statement pages(CatalogSql::db(c), "PRAGMA page_count");
    pages.step();
    CatalogSql::db(c).exec("PRAGMA max_page_count = " + std::to_string(pages.integer(0) + 64));  // 256 KiB more
    BloatedSeries bloated;
    const FarmOptions o = with_executor(bloated, 2);
    try {
      run_campaign(spec, c, o);
      FAIL() << "a full disk went unnoticed";
    } catch (const sql::SqliteError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("full"), std::string::npos) << what;
      EXPECT_NE(what.find("resume"), std::string::npos) << what;
    }
  }
  EXPECT_EQ(integrity(db), "ok");
  const auto after = outcome_table(db);
  for (const auto& [hash, outcome] : before) EXPECT_EQ(after.at(hash), outcome);
  // Space again: the same campaign finishes, the earlier outcomes untouched.
  Catalog c(db, Catalog::Access::read_write);
  const FarmOptions o = with_executor(synthetic, 2);
  const FarmReport r = run_campaign(spec, c, o);
  EXPECT_EQ(r.failed, 0);
  EXPECT_EQ(outcome_table(db).size(), 8u);
}

TEST(Catalog, TheSameCampaignWithAnotherSetUpIsRefusedNamingTheFields) {
  const std::string db = temp_db("setup");
  SyntheticExecutor synthetic;
  {
    Catalog c(db, Catalog::Access::read_write);
    const FarmOptions o = with_executor(synthetic);
    run_campaign(parse_campaign(tiny_spec(), "tiny.json"), c, o);
  }
  json other = tiny_spec();
  other["geometry"]["lz"] = 4;
  other["model"]["dt"] = 5e-4;
  Catalog c(db, Catalog::Access::read_write);
  const FarmOptions o = with_executor(synthetic);
  try {
    run_campaign(parse_campaign(other, "other.json"), c, o);
    FAIL() << "a changed set-up was pooled";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("$.geometry.lz: 3.0 stored, 4.0 in this spec"), std::string::npos) << what;
    EXPECT_NE(what.find("$.model.dt"), std::string::npos) << what;
  }
  // Neither spec nor tasks were added; more seeds of the same set-up are fine.
  ASSERT_TRUE(c.latest_spec());
  EXPECT_EQ(json::parse(*c.latest_spec())["geometry"]["lz"], 3.0);
  json more = tiny_spec();
  more["axes"]["seeds"] = 3;
  more["protocols"]["creep"]["T_max"] = 5;
  EXPECT_NO_THROW(run_campaign(parse_campaign(more, "more.json"), c, o));
}

// Read-only media: a catalog (no -wal beside it) on a read-only mount is read
// as immutable; one with a -wal but no -shm is a clear error. Needs a bind
// mount (root with CAP_SYS_ADMIN); skipped where there is none.
TEST(Catalog, ReadOnlyMediaAreReadAndAnUnreadableWalIsSaid) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("jamfarm_ro_" + std::to_string(getpid()));
  const fs::path src = dir / "src", ro = dir / "ro";
  fs::create_directories(src);
  fs::create_directories(ro);
  const std::string db = (src / "c.db").string();
  SyntheticExecutor synthetic;
  {
    Catalog c(db, Catalog::Access::read_write);
    const FarmOptions o = with_executor(synthetic);
    run_campaign(parse_campaign(tiny_spec(), "tiny.json"), c, o);
  }
  const auto table = outcome_table(db);
  fs::remove(db + "-shm");  // as a copy to read-only media may be
  const std::string mount = "mount --bind " + src.string() + " " + ro.string() + " 2>/dev/null && mount -o remount,bind,ro " +
                            ro.string() + " 2>/dev/null";
  if (std::system(mount.c_str()) != 0) {
    std::system(("umount " + ro.string() + " 2>/dev/null").c_str());
    fs::remove_all(dir);
    GTEST_SKIP() << "no bind mount here (needs CAP_SYS_ADMIN)";
  }
  const std::string on_ro = (ro / "c.db").string();
  EXPECT_EQ(outcome_table(on_ro), table);
  EXPECT_EQ(Catalog(on_ro, Catalog::Access::read_only).status_counts().size(), 1u);
  std::system(("umount " + ro.string()).c_str());
  std::ofstream(db + "-wal") << "not empty";  // a -wal whose transactions could not be read
  ASSERT_EQ(std::system(mount.c_str()), 0);
  try {
    Catalog c(on_ro, Catalog::Access::read_only);
    c.status_counts();
    ADD_FAILURE() << "a -wal without its -shm was ignored";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("read-only media"), std::string::npos) << e.what();
  }
  std::system(("umount " + ro.string()).c_str());
  fs::remove_all(dir);
}

}  // namespace
}  // namespace jamfarm
