#pragma once
// The task farm: runs a campaign's tasks in an OpenMP parallel loop with
// dynamic scheduling, each in its own engine, recording every outcome or
// failure in the catalog as it ends. Resumes what is left: tasks never
// finished run again (from their last checkpoint when they have one).
#include <atomic>
#include <cstdint>
#include <functional>
#include <string>

#include "catalog/catalog.hpp"
#include "scheduler/campaign_spec.hpp"

namespace jamfarm {

struct FarmOptions {
  int threads = 0;             // 0: OpenMP's default
  bool retry_failed = false;   // run the failed tasks again too
  bool progress = false;       // a progress line on stderr
  std::string host;            // recorded with each task
  std::string code_version;
  const std::atomic<bool>* stop = nullptr;  // set (e.g. by SIGINT): hand out nothing new, checkpoint, return
  // Test hook: called after each task commits (with the count so far).
  std::function<void(int)> after_task;
};

struct FarmReport {
  int total = 0, done = 0, failed = 0, skipped = 0, interrupted = 0, new_tasks = 0;
  double dV = 0;
  bool stopped = false;
};

FarmReport run_campaign(const CampaignSpec& spec, Catalog& catalog, const FarmOptions& options);

// Runs one task (its parameters are a one-point spec) from its packing,
// resuming its checkpoint if it has one, saving one every checkpoint_minutes.
// Returns the outcome JSON; throws on failure. `interrupted` is set when it
// stopped early on request (after saving a checkpoint).
nlohmann::json run_task(const TaskRecord& task, Catalog& catalog, const std::atomic<bool>* stop, bool& interrupted,
                        nlohmann::json& series);

}  // namespace jamfarm
