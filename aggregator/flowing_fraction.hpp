#pragma once
// phi_J2 in a finite box, from the fraction of packings that flow. Below
// phi_J2 a packing under sigma flows, above it none does; in a box of a few
// thousand grains each packing has its own limit, and the fraction that
// flows falls over a window of phi (seen: 0.6375 - 0.6425 in the paper's box,
// 92% to none). The eta fit, held at the lowest phi above every flow where
// none flowed, sits at the window's top and its bracket's half-width says
// nothing of the window. This fits the creep runs' outcomes (flowed or not)
// with P_flow(phi) = Phi((phi_half - phi) / width), Phi the normal
// distribution, by maximum likelihood: phi_half is where half the packings
// flow, with its 68% profile-likelihood interval, and width the spread of
// the packings' own limits.
#include <string>
#include <vector>

#include "aggregator/points.hpp"

namespace jamfarm {

struct FlowingFraction {
  bool ok = false;
  std::string reason;            // when not ok
  double phi_half = 0;           // half the packings flow here
  double phi_lo = 0, phi_hi = 0;  // its 68% interval (log-likelihood 0.5 below its maximum)
  double width = 0;              // of P_flow, at the maximum
  int points = 0, runs = 0, flowed = 0;
};

// The smallest width scanned: a step between two phi of the campaign's grid
// (0.0007 apart) has its phi_half anywhere between them.
inline constexpr double kFlowingFractionMinWidth = 1e-4;

// From the point summaries of one (sigma, mu): every point's valid creep
// runs (ordered and runaway runs left out, as the points count them), a run
// flowed when it flowed steadily (flow, flow_then_jam).
FlowingFraction flowing_fraction(const std::vector<PointSummary>& points);

// "0.6405 -0.0012 +0.0009, width 0.0021 (flowed in 45 of 61 creep runs at 11 phi)"
std::string to_text(const FlowingFraction& f);

}  // namespace jamfarm
