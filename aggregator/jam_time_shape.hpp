#pragma once
// Is a flow's jamming a constant-rate event? phi_J1's t_jam (a point's flow
// time over its jams, the flows still going included) is the mean of an
// exponential waiting time, which holds only if the chance to jam per unit
// time does not change as a flow goes on. This fits the flows' times with a
// Weibull law, S(t) = exp(-(t / lambda_phi)^k): one scale per phi where some
// flow jammed, one shape k for all (censored flows enter through S), and
// tests k = 1 (the exponential) by the likelihood ratio. k < 1: the flows
// that last are less likely to jam (t_jam from short runs is too short, from
// long ones too long); k > 1: jams wait for a time of their own.
#include <string>
#include <vector>

#include "aggregator/points.hpp"
#include "aggregator/runs.hpp"

namespace jamfarm {

struct JamTimeShape {
  bool ok = false;
  std::string reason;         // when not ok
  int points = 0, flows = 0, jams = 0;
  double shape = 1;           // k at the maximum of the likelihood
  double shape_lo = 1, shape_hi = 1;  // its 68% profile interval (log-likelihood 0.5 below)
  double p_exponential = 1;   // of the likelihood ratio of k against k = 1 (chi^2, 1 dof)
};

// Needs this many jams (at least two phi's worth of information on k).
inline constexpr int kJamTimeShapeMinJams = 5;

// From the creep runs at one (sigma, mu) that flowed (flow, flow_then_jam),
// at the phi where one of them jammed; ordered runs as the points count them.
JamTimeShape jam_time_shape(const std::vector<RunRecord>& runs, const AggregateOptions& o = {});

std::string to_text(const JamTimeShape& s);  // "Weibull shape 0.78 (0.63 - 0.96), exponential p = 0.23 (19 jams of 106 flows)"

}  // namespace jamfarm
