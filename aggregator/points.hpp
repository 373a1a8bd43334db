#pragma once
// Per (phi, sigma, mu) point, over its seeds: jamming statistics with the
// censored runs taken into account, flow, slip, structure, and the region
// (docs/regions.md states the rules).
#include <optional>
#include <string>
#include <vector>

#include "aggregator/runs.hpp"

namespace jamfarm {

// The regions of the phase diagram, in order of phi (docs/regions.md), and
// none: a point without creep runs.
enum class Region { none, flow, flow_and_jam, slip_and_jam, jam };
// "Flow", "Flow & Jam", "Slip & Jam", "Jam" (as the paper writes them), "" for none.
const char* to_string(Region r);

struct AggregateOptions {
  bool include_ordered = false;  // runs flagged ordered (Q6) are left out unless asked
};

struct Estimate {
  double value = 0, error = 0;
  int n = 0;  // the runs it is made of (one run: error = |value|, a placeholder, not a spread)
};

struct PointSummary {
  double phi = 0, sigma = 0, mu = 0;
  int creep_runs = 0, flow = 0, flow_then_jam = 0, slip_then_jam = 0, jam = 0, runaway = 0;
  int ordered_left_out = 0;
  int jammed() const { return flow_then_jam + slip_then_jam + jam; }
  double jam_fraction = 0;         // of the creep runs, jammed within their run
  // of the runs that flowed (flow, flow_then_jam), jammed within their run
  double flow_jam_fraction() const {
    return flow + flow_then_jam > 0 ? static_cast<double>(flow_then_jam) / (flow + flow_then_jam) : 0.0;
  }
  // Mean jamming time of the flows, exponential maximum likelihood with right
  // censoring over the runs that flowed: tau_hat = (sum of t_jam of the
  // flow_then_jam runs + sum of T of the censored flows) / flow_then_jam,
  // error tau_hat / sqrt(flow_then_jam). With no flow jammed only a lower
  // bound. Slip-then-jam runs (never a steady flow) do not enter it.
  std::optional<Estimate> t_jam;
  double t_jam_lower_bound = 0;    // sum of the flows' observed times (tau)
  double naive_t_jam = 0;          // mean of the flow_then_jam runs' t_jam alone (biased low)
  std::optional<Estimate> v_s, eta;  // over the runs with steady flow: mean and standard error
  int flowing_runs = 0;
  std::optional<Estimate> slip;    // Delta L over the stress cycles that came to rest
  int cycle_runs = 0;
  // Cycles still moving at the end of their rest at sigma = 0 (relax_max):
  // their final displacement is a drift, not a residual; not in slip.
  int cycles_not_at_rest = 0;
  // Cycles that came to rest unjammed, fewer than kRigidContactNumber
  // contacts per grain: no solid whose slip Delta L could measure (the plate
  // sits on a loose packing, anywhere); not in slip either.
  int cycles_unjammed = 0;
  // Creep runs that jammed under sigma and unjammed when unloaded (their
  // unloaded_Z below kRigidContactNumber): jammed by the stress alone.
  int unjammed_on_unload = 0;
  std::optional<Estimate> Z_flowing, P_flowing, Z_jammed, P_jammed, G;
  // G's isotropy: the largest |xi(theta)| of any direction of any modulus
  // run (the paper: within ~4%).
  std::optional<double> G_anisotropy;
  Region region = Region::none;
};

// Below this mean contact number a packing at rest is not rigid: an
// isostatic frictional packing has d + 1 = 4 contacts per grain among its
// non-rattlers, and the mean over all grains stays above 3 with up to a
// quarter of them rattlers (seen at rest after a cycle: 0.04 - 2.3 in the
// demo box, where the unloaded packing unjams, against 3.7 - 6.9 where it
// holds, nothing between).
inline constexpr double kRigidContactNumber = 3.0;

// Groups the runs by point (exact phi, sigma, mu) and summarises each.
std::vector<PointSummary> summarize_points(const std::vector<RunRecord>& runs, const AggregateOptions& o = {});
PointSummary summarize_point(const std::vector<RunRecord>& runs_of_one_point, const AggregateOptions& o = {});

}  // namespace jamfarm
