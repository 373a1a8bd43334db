// The jamfarm program: errors a user can act on, and a non-zero exit.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>

namespace {

struct Result {
  int status;
  std::string output;
};

Result run(const std::string& args) {
  const std::string out = ::testing::TempDir() + "jamfarm_cli_out.txt";
  const std::string cmd = std::string(JAMFARM_BIN) + " " + args + " > " + out + " 2>&1";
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

}  // namespace
