#pragma once
// The farm over MPI ranks (`mpirun -np K jamfarm run SPEC --db FILE`).
// Rank 0 is the catalog's single writer: it plans (calibration included),
// hands out packings and then tasks one at a time, longest first, to the
// workers that ask, and commits each result as it arrives. A worker runs
// `threads` tasks at once (compute threads) and talks to rank 0 only from
// its main thread. All traffic is non-blocking and polled with short sleeps,
// so no rank spins on a core it does not compute on.
//
// Stopping (SIGTERM / SIGUSR1 on any rank, or `stop` set on rank 0): rank 0
// tells every worker; in-flight creep runs save a checkpoint and return;
// rank 0 commits those and hands out nothing new. A worker that dies takes
// only its in-flight tasks: they stay `running` and are retried on resume.
#include <atomic>
#include <string>

#include "scheduler/farm.hpp"
#include "scheduler/mpi_launch.hpp"

namespace jamfarm::mpi {

// MPI_Init_thread / MPI_Finalize, for the life of a command.
class Session {
 public:
  Session(int& argc, char**& argv);
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;
  int rank() const { return rank_; }
  int size() const { return size_; }
  // Rank 0's text on every rank.
  std::string broadcast(const std::string& text_on_rank0) const;
  [[noreturn]] void abort(int code) const;

 private:
  int rank_ = 0, size_ = 1;
};

// Rank 0: runs `spec` into the catalog at `db_path` with the other ranks as
// workers and returns the report. Other ranks: work until rank 0 is done;
// their report is empty. `options.threads` is per worker (0 means 1).
FarmReport run_campaign(const Session& session, const CampaignSpec& spec, const std::string& db_path,
                        const FarmOptions& options);

}  // namespace jamfarm::mpi
