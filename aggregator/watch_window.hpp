#pragma once
// The creep runs as they would have been had each been watched for at most
// a given time: the jamming statistics of a shorter T_max, from the same
// runs. Under the constant jamming rate that t_jam's estimator assumes,
// phi_J1 must not depend on that time beyond its error; where it does, the
// flows' hazard changes with time (docs/regions.md, "The watch window").
#include <vector>

#include "aggregator/runs.hpp"

namespace jamfarm {

// What a watch time changed.
struct WatchCounts {
  int shortened = 0;      // creep runs cut at the watch time
  int jams_censored = 0;  // flows that jammed after it: now flows, censored there
  int left_out = 0;       // packings that stopped only after it without a steady flow: unclassified in that time
};

struct WatchedRuns {
  std::vector<RunRecord> runs;
  WatchCounts counts;
};

// Every creep run longer than watch_time ends there: a flow that jammed
// later is a censored flow (its Z and P those of its flow); a run that slips
// and jams, or jams, after it is left out. v_s and eta stay those of the
// whole steady flow. Other protocols and shorter runs are unchanged.
WatchedRuns watched_for(const std::vector<RunRecord>& runs, double watch_time);

}  // namespace jamfarm
