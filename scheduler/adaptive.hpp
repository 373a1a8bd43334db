#pragma once
// Adaptive campaigns: from the outcomes of the completed rounds only, the
// aggregator's estimates of each targeted line, and the runs of the next
// round placed where they reduce those lines' errors. A pure function of its
// inputs (no clock, no thread order), so a resumed or re-run campaign
// proposes the same tasks. The rules are stated in docs/adaptive.md.
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "aggregator/runs.hpp"
#include "catalog/catalog.hpp"
#include "scheduler/campaign_spec.hpp"

namespace jamfarm {

// A run of the next round.
struct Proposal {
  double phi = 0, sigma = 0, mu = 0;
  std::string protocol;              // creep or cycle
  long seed = 0;
  std::optional<double> creep_t_max;  // a longer creep run than the spec's
  std::string reason;                // why it was added (stored with the task)
};

// A task already in the catalog (any status): where, which protocol, which
// seed, whether it failed because its packing cannot be prepared, and
// whether it finished (its packing was prepared).
struct PlacedTask {
  double phi = 0, sigma = 0, mu = 0;
  std::string protocol;
  long seed = 0;
  bool unpackable = false;
  bool done = false;
};

// The current estimate of one targeted line.
struct LineStatus {
  double sigma = 0, mu = 0;
  Line line = Line::J1;
  bool ok = false;           // the aggregator located it
  std::string note;          // when not ok: what is missing
  double phi_c = 0, error = 0, precision = 0;
  // The bar's two sides (phi_J1's may differ: docs/regions.md); `error`,
  // which the target is judged by, is the larger.
  double error_below = 0, error_above = 0;
  double exponent = 0, exponent_err = 0, chi2_dof = 0;
  // False while phi_J2 is held at a bracket whose upper end (the lowest phi
  // above every flow where none flowed) has fewer than seeds.min creep runs,
  // or phi_J3 at one whose upper end (the lowest phi above a slipping one
  // where Delta L vanished) has fewer than seeds.min stress cycles: that end
  // says "no flow" ("no slip") on too few packings to hold the line (`note`).
  bool confirmed = true;
  // phi_J2: where half the packings flow (aggregator/flowing_fraction.hpp),
  // as text, beside the eta fit; not what the target is judged by.
  std::string flowing_fraction;
  // phi_J3: the cusp of the jammed packings' pressure
  // (aggregator/pressure_cusp.hpp), as text, beside the Delta L fit; not
  // what the target is judged by.
  std::string pressure_cusp;
  // phi_J1: whether its counts ask for a divergence at all, against a t_jam
  // that only grows exponentially (aggregator/jam_rate_divergence.hpp), as
  // text; empty where no test could be made.
  std::string divergence;
  // What keeps the target out of the spec's reach, when the planner can
  // tell (phi_J1's watch wanting more runs than seeds.max leaves); empty
  // otherwise.
  std::string out_of_reach;
  bool met() const { return ok && confirmed && error <= precision; }
  std::string estimate() const;  // "0.6381 -0.0051 +0.0003", or "0.6425 +- 0.0003"
};

struct RoundPlan {
  int round = 0;                       // the round these proposals would make
  std::vector<LineStatus> lines;       // every targeted line, from the completed rounds
  std::vector<Proposal> proposals;     // empty when the campaign stops
  enum class Stop { none, converged, budget, task_cap, round_cap, stalled } stop = Stop::none;
  std::string stop_text;               // why it stops, for the user
  nlohmann::json summary() const;      // stored with the round
};
const char* to_string(RoundPlan::Stop s);

// The next round of an adaptive spec, from the runs of the completed rounds
// (every finished run in the catalog), the tasks already placed and what the
// campaign has spent. `bootstrap`: replicas of the aggregator's error bars.
RoundPlan propose_round(const CampaignSpec& spec, int next_round, const std::vector<RunRecord>& runs,
                        const std::vector<PlacedTask>& placed, const Spent& spent, int bootstrap = 200);

std::vector<PlacedTask> placed_tasks(const std::vector<TaskRecord>& tasks);

}  // namespace jamfarm
