#pragma once
// The task farm: runs a campaign's tasks in an OpenMP parallel loop with
// dynamic scheduling, each in its own engine, recording every outcome or
// failure in the catalog as it ends. Resumes what is left: tasks never
// finished run again (from their last checkpoint when they have one).
// The MPI farm (mpi_farm.hpp) shares its plan (plan_farm) and its rules.
#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "catalog/catalog.hpp"
#include "scheduler/campaign_spec.hpp"
#include "scheduler/shard.hpp"

namespace jamfarm {

struct FarmOptions {
  int threads = 0;             // 0: OpenMP's default
  bool retry_failed = false;   // run the failed tasks again too
  bool progress = false;       // a progress line on stderr
  std::string host;            // recorded with each task
  std::string code_version;
  Shard shard;                 // run only this share of the tasks (default: all)
  const std::atomic<bool>* stop = nullptr;  // set (e.g. by SIGINT): hand out nothing new, checkpoint, return
  // Test hook: called after each task commits (with the count so far).
  std::function<void(int)> after_task;
};

struct FarmReport {
  int total = 0, done = 0, failed = 0, skipped = 0, interrupted = 0, new_tasks = 0;
  double dV = 0;
  bool stopped = false;
};

// What a farm has to do, read from the catalog after registering the spec,
// calibrating phi and adding the spec's (shard's) new tasks.
struct FarmPlan {
  double dV = 0;
  int new_tasks = 0;
  std::vector<TaskRecord> todo;                  // most expensive first
  std::vector<std::string> missing_packings;     // hashes not yet in the catalog ...
  std::map<std::string, nlohmann::json> packing_params;  // ... and their canonical parameters
};
FarmPlan plan_farm(const CampaignSpec& spec, Catalog& catalog, const FarmOptions& options);

FarmReport run_campaign(const CampaignSpec& spec, Catalog& catalog, const FarmOptions& options);

// This machine's name, as recorded with each task it runs.
std::string host_name();

}  // namespace jamfarm
