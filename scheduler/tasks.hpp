#pragma once
// From a campaign to tasks: one task per (phi, sigma, mu) point, seed and
// protocol, identified by the hash of its canonical parameters. A task's
// parameters are themselves a one-point campaign spec, so a task can always be
// re-read (parse_campaign) and run without the spec it came from.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "catalog/catalog.hpp"
#include "scheduler/campaign_spec.hpp"

namespace jamfarm {

// 128-bit hash of a canonical text, as 32 hex digits.
std::string content_hash(const std::string& text);
std::uint64_t content_hash64(const std::string& text);

// The canonical parameters of the phi calibration of a campaign's geometry.
nlohmann::json calibration_params(const CampaignSpec& spec);

struct TaskPlan {
  std::vector<TaskRecord> tasks;
  std::map<std::string, nlohmann::json> packings;  // packing hash -> its canonical parameters
  struct Task {
    TaskRecord record;
    nlohmann::json packing;  // its packing's canonical parameters
  };
};
// Every task of the spec's grid (of an adaptive spec: its first round).
TaskPlan plan_tasks(const CampaignSpec& spec, double dV);
// One task of the spec at a point, seed and protocol; a creep run's T_max may
// differ from the spec's (adaptive rounds ask for longer runs).
TaskPlan::Task make_task(const CampaignSpec& spec, double dV, const CampaignSpec::Point& point, long seed,
                         const std::string& protocol, std::optional<double> creep_t_max = std::nullopt);

// The prepared packing of a packing's canonical parameters (deterministic:
// the preparation seed derives from them).
PreparedPacking prepare_from_params(const nlohmann::json& packing_params, const EngineOptions& options,
                                    const std::atomic<bool>* stop = nullptr);

// A task whose packing cannot be prepared fails with this reason. The
// adaptive planner reads back the ones whose phi does not pack in the
// geometry (the grains do not fit); a packing that still moves after its
// relaxation, or any other error, fails that task only.
std::string unpackable_failure(const std::string& why);
bool failed_unpackable(const TaskRecord& t);

// Rough cost of a task in particle-steps (the upper bound T_max / dt for a
// creep run): the farm runs the expensive ones first, `plan` sums them.
double task_cost(const CampaignSpec& one_point);

}  // namespace jamfarm
