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
}

TEST(RunOne, SmallCreepRunPrintsItsOutcomeAsJson) {
  const Result r = run("run-one --phi 0.55 --sigma 2e-3 --mu 0.1 --lx 5 --ly 5 --lz 3 --plates lattice --nominal --T 1 --json");
  ASSERT_EQ(r.status, 0) << r.output;
  for (const char* key : {"\"regime\"", "\"v_s\"", "\"v_s_err\"", "\"eta\"", "\"t_jam\"", "\"censored\"",
                          "\"displacement\"", "\"slip\"", "\"G\"", "\"Z\"", "\"P\"", "\"steps\"", "\"sim_time\"",
                          "\"stop_reason\""})
    EXPECT_NE(r.output.find(key), std::string::npos) << key;
}

}  // namespace
