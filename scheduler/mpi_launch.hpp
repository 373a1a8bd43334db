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

}  // namespace jamfarm::mpi
