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
// Thrown when a farm stopped on request (a signal) with everything stored:
// main exits with kExitInterrupted, so a job script can tell "resume me"
// from an error.
struct Interrupted : std::runtime_error {
  Interrupted() : std::runtime_error("stopped on request") {}
};
constexpr int kExitInterrupted = 3;

// `mpi_session`: the MPI job this process is a rank of, or null.
void add_campaign_commands(CLI::App& app, const mpi::Session* mpi_session);

}  // namespace jamfarm::app
