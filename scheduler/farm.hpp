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
#include <optional>
#include <string>
#include <vector>

#include "catalog/catalog.hpp"
#include "scheduler/adaptive.hpp"
#include "scheduler/campaign_spec.hpp"
#include "scheduler/shard.hpp"
#include "scheduler/task_runner.hpp"

namespace jamfarm {

struct FarmOptions {
  int threads = 0;             // 0: OpenMP's default
  bool retry_failed = false;   // run the failed tasks again too
  bool progress = false;       // a progress line on stderr
  double progress_interval = 30;  // seconds between progress lines in a log (not a terminal)
  std::string host;            // recorded with each task
  std::string code_version;
  Shard shard;                 // run only this share of the tasks (default: all)
  const std::atomic<bool>* stop = nullptr;  // set (e.g. by SIGINT): hand out nothing new, checkpoint, return
  // Test hook: called after each task commits (with the count so far).
  std::function<void(int)> after_task;
  // What prepares packings and runs tasks (default: the engine; tests: a fake).
  TaskExecutor* executor = nullptr;
  int bootstrap = 200;  // adaptive campaigns: replicas of the estimates each round is proposed from
  std::string calibration_from;  // another catalog whose calibration of the same set-up to reuse
};

struct FarmReport {
  int total = 0, done = 0, failed = 0, skipped = 0, interrupted = 0, new_tasks = 0;
  double dV = 0;
  bool stopped = false;
  // Adaptive campaigns: the rounds made, why they ended, the lines' estimates then.
  int rounds = 0;
  std::string adaptive_stop;
  std::vector<LineStatus> lines;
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
// The catalog's runnable tasks (and the packings they still need).
FarmPlan runnable_plan(Catalog& catalog, const FarmOptions& options,
                       const std::map<std::string, nlohmann::json>& packing_params);
// Prepares the plan's packings and runs its tasks, adding to the report.
void run_plan(const CampaignSpec& spec, Catalog& catalog, const FarmOptions& options, const FarmPlan& plan,
              FarmReport& report);

// Runs the campaign: its grid, or an adaptive campaign's rounds until they stop.
FarmReport run_campaign(const CampaignSpec& spec, Catalog& catalog, const FarmOptions& options);

// Adaptive campaigns (adaptive_farm.cpp): once the last round is complete,
// proposes, stores and runs the next, until the campaign stops (converged,
// budget, caps, stalled) or is stopped on request.
void run_rounds(const CampaignSpec& spec, Catalog& catalog, const FarmOptions& options, double dV, FarmReport& report);
// One step of that loop: the next round proposed and stored, and its plan;
// nothing when the campaign stops (report.adaptive_stop says why).
std::optional<FarmPlan> add_next_round(const CampaignSpec& spec, Catalog& catalog, const FarmOptions& options,
                                       double dV, FarmReport& report);
// The next round as it would be proposed from the catalog now (status, plan).
RoundPlan next_round(const CampaignSpec& spec, Catalog& catalog, int bootstrap = 200);

// This machine's name, as recorded with each task it runs.
std::string host_name();

}  // namespace jamfarm
