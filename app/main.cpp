// jamfarm: the one command-line program. Each subcommand lives in its own file.
#include <CLI/CLI.hpp>
#include <cstring>
#include <exception>
#include <iostream>
#include <optional>

#include "jamfarm_commit.hpp"
#include "app/commands.hpp"
#include "scheduler/mpi_launch.hpp"
#ifdef JAMFARM_HAVE_MPI
#include "scheduler/mpi_farm.hpp"
#endif

int main(int argc, char** argv) {
  // Under mpirun/srun, `run` and `resume` farm over the ranks; any other
  // command runs once, on rank 0.
  const bool farm_command = argc > 1 && (std::strcmp(argv[1], "run") == 0 || std::strcmp(argv[1], "resume") == 0);
  if (farm_command && jamfarm::mpi::srun_without_mpi()) {
    std::cerr << "jamfarm: error: started by srun as one of " << std::getenv("SLURM_STEP_NUM_TASKS")
              << " tasks without MPI (no PMI/PMIx in the environment): every task would run the whole campaign. "
                 "Use srun --mpi=pmix (or pmi2), or mpirun (docs/cluster.md).\n";
    return 1;
  }
  const jamfarm::mpi::Session* session = nullptr;
#ifdef JAMFARM_HAVE_MPI
  std::optional<jamfarm::mpi::Session> mpi;
  if (jamfarm::mpi::launched()) {
    mpi.emplace(argc, argv);
    if (mpi->rank() != 0 && !farm_command) return 0;
    session = &*mpi;
  }
#else
  if (jamfarm::mpi::launched() && farm_command) {
    std::cerr << "jamfarm: error: started by an MPI launcher, but this jamfarm was built without MPI: every rank "
                 "would run the whole campaign. Install libopenmpi-dev and rebuild, or run without mpirun.\n";
    return 1;
  }
#endif
  CLI::App app{"jamfarm: the jamming phase diagram of frictional grains"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "jamfarm " JAMFARM_VERSION " (commit " JAMFARM_COMMIT ")");
  jamfarm::app::add_bench_command(app);
  jamfarm::app::add_run_one_command(app);
  jamfarm::app::add_campaign_commands(app, session);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "jamfarm: error: " << e.what() << "\n(jamfarm --help, or jamfarm COMMAND --help, lists the options)\n";
    return jamfarm::app::kExitUsage;
  } catch (const jamfarm::app::Interrupted&) {
    return jamfarm::app::kExitInterrupted;
  } catch (const jamfarm::app::TasksFailed&) {
    return jamfarm::app::kExitTasksFailed;
  } catch (const std::exception& e) {
    std::cerr << "jamfarm: error: " << e.what() << "\n";
    return jamfarm::app::kExitError;
  }
  return 0;
}
