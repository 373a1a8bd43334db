#include "aggregator/watch_window.hpp"

#include <algorithm>
#include <stdexcept>

namespace jamfarm {

WatchedRuns watched_for(const std::vector<RunRecord>& runs, double watch_time) {
  if (!(watch_time > 0)) throw std::invalid_argument("watch time must be > 0 tau");
  WatchedRuns out;
  for (RunRecord r : runs) {
    // (a run that jammed ran to t_jam at least, whatever its t_end says)
    if (r.protocol != "creep" || std::max(r.t_end, r.t_jam.value_or(0.0)) <= watch_time) {
      out.runs.push_back(r);
      continue;
    }
    ++out.counts.shortened;
    const bool stopped_later = r.t_jam && *r.t_jam > watch_time;
    if (stopped_later && r.regime == "flow_then_jam") {
      ++out.counts.jams_censored;
      r.regime = "flow";
      r.t_jam.reset();
      r.censored = true;
      if (r.Z_flowing) r.Z = *r.Z_flowing;
      if (r.P_flowing) r.P = *r.P_flowing;
      r.Z_flowing.reset();
      r.P_flowing.reset();
    } else if (stopped_later && (r.regime == "slip_then_jam" || r.regime == "jam")) {
      ++out.counts.left_out;
      continue;
    }
    // (a run still flowing, or one that stopped before watch_time, keeps its
    // outcome; a censored flow's exposure is now watch_time)
    if (!r.t_jam) r.t_end = watch_time;
    out.runs.push_back(r);
  }
  return out;
}

}  // namespace jamfarm
