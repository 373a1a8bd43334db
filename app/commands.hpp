#pragma once
// The subcommands of the jamfarm program; each adds itself to the CLI11 app and
// runs from its callback. Errors are thrown as exceptions with a message that
// names what was wrong; main prints them and exits non-zero.
#include <CLI/CLI.hpp>
#include <stdexcept>

namespace jamfarm::mpi {
class Session;  // scheduler/mpi_farm.hpp, in builds with MPI
}

namespace jamfarm::app {

void add_bench_command(CLI::App& app);
void add_run_one_command(CLI::App& app);
// Exit codes (README, docs/cluster.md): 0 done; 1 an error (the message says
// what); 2 a command-line mistake; 3 stopped on request (a signal) with
// everything stored: resume; 4 the campaign ran, but some tasks failed (each
// with its reason in `jamfarm status`).
constexpr int kExitError = 1, kExitUsage = 2, kExitInterrupted = 3, kExitTasksFailed = 4;
// Thrown when a farm stopped on request, so a job script can tell "resume me"
// from an error.
struct Interrupted : std::runtime_error {
  Interrupted() : std::runtime_error("stopped on request") {}
};
// Thrown when a farm ended with failed tasks (after reporting them).
struct TasksFailed : std::runtime_error {
  TasksFailed() : std::runtime_error("some tasks failed") {}
};

// plan, run, resume, merge, status, query, export. `mpi_session`: the MPI job
// this process is a rank of, or null.
void add_campaign_commands(CLI::App& app, const mpi::Session* mpi_session);
void add_plan_command(CLI::App& app);
void add_status_command(CLI::App& app);
void add_query_command(CLI::App& app);
void add_export_command(CLI::App& app);

}  // namespace jamfarm::app
