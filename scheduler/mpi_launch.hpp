#pragma once
// Whether an MPI launcher (mpirun, srun) started this process: known from its
// environment, so a build without MPI can refuse to run as many copies.
#include <cstdlib>

namespace jamfarm::mpi {

inline bool launched() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK", "MPI_LOCALNRANKS"})
    if (std::getenv(v)) return true;
  return false;
}

// A Slurm job step of several tasks (srun -n K) that no MPI plugin wired up:
// each task would be a separate jamfarm running the whole campaign.
inline bool srun_without_mpi() {
  const char* n = std::getenv("SLURM_STEP_NUM_TASKS");
  return n && std::atoi(n) > 1 && !launched();
}

}  // namespace jamfarm::mpi
