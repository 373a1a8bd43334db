// The jamfarm program: errors a user can act on, and a non-zero exit.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

namespace {

struct Result {
  int status;
  std::string output;
};

Result run(const std::string& args, const std::string& env = "") {
  // One file per process: CTest runs these tests side by side.
  const std::string out = ::testing::TempDir() + "jamfarm_cli_out_" + std::to_string(::getpid()) + ".txt";
  const std::string cmd = env + std::string(JAMFARM_BIN) + " " + args + " > " + out + " 2>&1";
  const int raw = std::system(cmd.c_str());
  std::ifstream in(out);
  std::stringstream ss;
  ss << in.rdbuf();
  return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, ss.str()};
}

void expect_error(const std::string& args, const std::string& message) {
  const Result r = run(args);
  EXPECT_NE(r.status, 0) << args;
  EXPECT_NE(r.output.find(message), std::string::npos) << args << "\n" << r.output;
}

TEST(RunOneArguments, AreValidatedWithClearMessages) {
  expect_error("run-one --phi 0.9 --nominal", "--phi 0.9");
  expect_error("run-one --phi 0.9 --nominal", "densest packing");
  expect_error("run-one --sigma -1 --nominal", "--sigma");
  expect_error("run-one --mu -0.1 --nominal", "--mu");
  expect_error("run-one --protocol shake --nominal", "--protocol");
  expect_error("run-one --prep vibrate --nominal", "--prep");
  expect_error("run-one --scene /nonexistent.json", "/nonexistent.json");
  expect_error("run-one --dv 3 --nominal", "excludes");
  expect_error("bogus", "subcommand");
  expect_error("run-one --lx 5 --ly 5 --lz -1 --nominal --T 2", "--lz");
  expect_error("run-one --lx 1e5 --ly 1e5 --nominal", "--lx");
  expect_error("run-one --lx nan --nominal", "--lx");
  expect_error("run-one --dv 1e9", "--dv");
  expect_error("run-one --seed -1 --nominal", "--seed");
  expect_error("run-one --sigma 2 --nominal", "--sigma");
  expect_error("run-one --T 1e300 --nominal", "--T");
}

TEST(RunOne, SmallCreepRunPrintsItsOutcomeAsJson) {
  const Result r = run("run-one --phi 0.55 --sigma 2e-3 --mu 0.1 --lx 5 --ly 5 --lz 3 --plates lattice --nominal --T 1 --json");
  ASSERT_EQ(r.status, 0) << r.output;
  for (const char* key : {"\"regime\"", "\"v_s\"", "\"v_s_err\"", "\"eta\"", "\"t_jam\"", "\"censored\"",
                          "\"displacement\"", "\"slip\"", "\"G\"", "\"Z\"", "\"P\"", "\"steps\"", "\"sim_time\"",
                          "\"stop_reason\""})
    EXPECT_NE(r.output.find(key), std::string::npos) << key;
}

TEST(ExitCodes, UsageErrorsTwoFailedTasksFourDoneZero) {
  Result r = run("run --bogus");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("jamfarm: error:"), std::string::npos) << r.output;
  EXPECT_EQ(run("plan").status, 2);
  EXPECT_EQ(run("--version").status, 0);
  EXPECT_EQ(run("run /nonexistent/spec.json --db /tmp/x.db").status, 1);
  r = run("run /nonexistent/spec.json --db /tmp/x.db", "SLURM_STEP_NUM_TASKS=4 ");  // srun -n 4, no MPI plugin
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("srun --mpi=pmix"), std::string::npos) << r.output;
  // A campaign whose one task fails (its phi cannot be packed: the dV given
  // makes it far denser than any packing) ran, but exits 4.
  const std::string dir = ::testing::TempDir();
  const std::string spec = dir + "jamfarm_cli_failing.json", db = dir + "jamfarm_cli_failing.db";
  std::remove(db.c_str());
  std::ofstream(spec) << R"({"name": "failing", "geometry": {"lx": 5, "ly": 5, "lz": 3},
    "preparation": {"plates": {"kind": "lattice"}}, "phi_calibration": {"mode": "fixed", "dV": -20},
    "protocols": {"creep": {"T_max": 1}}, "axes": {"phi": [0.7], "sigma": [2e-3], "mu": [0.1], "seeds": 1}})";
  r = run("run " + spec + " --db " + db + " --threads 1");
  EXPECT_EQ(r.status, 4) << r.output;
  EXPECT_NE(r.output.find("1 tasks failed"), std::string::npos) << r.output;
  EXPECT_EQ(run("status --db " + db).status, 0);
}

// plan, status and query as a script would use them, and slim: on one small
// campaign run for real.
TEST(CampaignCommands, PlanStatusQueryAndSlimSayWhatTheCatalogHolds) {
  const std::string dir = ::testing::TempDir();
  const std::string spec = dir + "jamfarm_cli_small.json", db = dir + "jamfarm_cli_small.db",
                    slim = dir + "jamfarm_cli_small_slim.db";
  for (const auto& f : {db, slim}) std::remove(f.c_str());
  std::ofstream(spec) << R"({"name": "small", "geometry": {"lx": 5, "ly": 5, "lz": 3},
    "preparation": {"plates": {"kind": "lattice"}}, "phi_calibration": {"mode": "fixed", "dV": 0},
    "protocols": {"creep": {"T_max": 1}}, "axes": {"phi": {"from": 0.55, "to": 0.56, "step": 0.01},
    "sigma": [2e-3], "mu": [0.1], "seeds": 1}})";
  Result r = run("plan " + spec + " --json");
  ASSERT_EQ(r.status, 0) << r.output;
  nlohmann::json plan = nlohmann::json::parse(r.output);
  EXPECT_EQ(plan["axes"]["phi"].size(), 2u) << r.output;  // what from/step produce
  ASSERT_EQ(plan["tasks"].size(), 2u);
  EXPECT_EQ(plan["task_identities"], "final");
  // The rate jamfarm bench left in the user's cache prices a plan.
  const std::string cache = dir + "jamfarm_cli_cache";
  std::filesystem::create_directories(cache + "/jamfarm");
  std::ofstream(cache + "/jamfarm/engine-rate.json")
      << R"({"particle_steps_per_s": 2.5e7, "host": "testhost", "when": "2026-12-16T00:00:00Z"})";
  r = run("plan " + spec + " --json", "XDG_CACHE_HOME=" + cache + " ");
  const nlohmann::json cached = nlohmann::json::parse(r.output);
  EXPECT_EQ(cached["cost"]["rate"], 2.5e7) << r.output;
  EXPECT_NE(cached["cost"]["rate_from"].get<std::string>().find("testhost"), std::string::npos) << r.output;
  r = run("plan " + spec + " --tasks");
  EXPECT_NE(r.output.find(plan["tasks"][0]["hash"].get<std::string>().substr(0, 12)), std::string::npos) << r.output;

  r = run("run " + spec + " --db " + db + " --threads 1 --quiet");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(r.output.find("jamfarm: ["), std::string::npos) << "--quiet printed progress:\n" << r.output;
  EXPECT_NE(r.output.find("2 done"), std::string::npos) << r.output;  // the summary stays

  r = run("plan " + spec + " --db " + db + " --json");
  plan = nlohmann::json::parse(r.output);
  EXPECT_EQ(plan["catalog"]["by_status"]["done"], 2) << r.output;
  EXPECT_EQ(plan["cost"]["left_particle_steps"], 0.0) << r.output;
  EXPECT_NE(plan["cost"]["rate_from"].get<std::string>().find("measured"), std::string::npos) << r.output;

  r = run("status --db " + db + " --json");
  ASSERT_EQ(r.status, 0) << r.output;
  const nlohmann::json status = nlohmann::json::parse(r.output);
  EXPECT_EQ(status["total"]["done"], 2);
  EXPECT_TRUE(status["writer"].is_null());
  EXPECT_GT(status["spent"]["particle_steps"].get<double>(), 0);

  r = run("query --db " + db + " --columns phi,v_s,t_jam");
  EXPECT_NE(r.output.find("[D/tau]"), std::string::npos) << r.output;  // the units row
  EXPECT_NE(r.output.find("2 rows"), std::string::npos) << r.output;

  r = run("slim --db " + db + " --out " + slim);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("2 packing scenes"), std::string::npos) << r.output;
  EXPECT_EQ(run("query --db " + slim + " --columns phi,v_s,t_jam --format csv").output,
            run("query --db " + db + " --columns phi,v_s,t_jam --format csv").output);
  r = run("resume --db " + slim + " --threads 1");
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("0 new tasks; ran 0"), std::string::npos) << r.output;
  EXPECT_NE(run("slim --db " + db + " --out " + slim).status, 0);  // never overwrites
  // The slim copy prices its runs as the original does, and a new task on a
  // packing whose scene it dropped prepares it again.
  const auto spent = [&](const std::string& file) {
    return nlohmann::json::parse(run("status --db " + file + " --json").output)["spent"]["particle_steps"];
  };
  EXPECT_EQ(spent(slim), spent(db));
  const std::string cycles = dir + "jamfarm_cli_small_cycles.json";
  std::ofstream(cycles) << R"({"name": "small", "geometry": {"lx": 5, "ly": 5, "lz": 3},
    "preparation": {"plates": {"kind": "lattice"}}, "phi_calibration": {"mode": "fixed", "dV": 0},
    "protocols": {"creep": {"T_max": 1}, "cycle": {"rate": 2e-3, "relax_max": 1}},
    "axes": {"phi": {"from": 0.55, "to": 0.56, "step": 0.01}, "sigma": [2e-3], "mu": [0.1], "seeds": 1}})";
  r = run("run " + cycles + " --db " + slim + " --threads 1 --quiet");
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("2 new tasks; ran 2: 2 done, 0 failed"), std::string::npos) << r.output;
}

}  // namespace
