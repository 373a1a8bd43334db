#include "aggregator/flowing_fraction.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "aggregator/line.hpp"

namespace jamfarm {

namespace {

struct Count {
  double phi;
  int n, flowed;
};

// log Phi(z); log (1 - Phi(z)) is log_phi(-z). erfc keeps both tails without
// cancellation; far out they underflow to -inf, which only rules that width out.
double log_phi(double z) { return std::log(0.5 * std::erfc(-z / std::sqrt(2.0))); }

double log_likelihood(const std::vector<Count>& counts, double phi_half, double width) {
  double l = 0;
  for (const Count& c : counts) {
    const double z = (phi_half - c.phi) / width;
    if (c.flowed > 0) l += c.flowed * log_phi(z);
    if (c.n > c.flowed) l += (c.n - c.flowed) * log_phi(-z);
  }
  return l;
}

}  // namespace

FlowingFraction flowing_fraction(const std::vector<PointSummary>& points) {
  FlowingFraction f;
  std::vector<Count> counts;
  double top_flow = -1, lowest_held = 2;  // the highest phi where one flowed, the lowest where one did not
  for (const PointSummary& p : points) {
    const int n = p.creep_runs - p.runaway, flowed = p.flow + p.flow_then_jam;
    if (n <= 0) continue;
    counts.push_back({p.phi, n, flowed});
    f.runs += n;
    f.flowed += flowed;
    if (flowed > 0) top_flow = std::max(top_flow, p.phi);
    if (flowed < n) lowest_held = std::min(lowest_held, p.phi);
  }
  f.points = static_cast<int>(counts.size());
  if (f.flowed == 0) {
    f.reason = "no creep run flowed";
    return f;
  }
  bool stopped_above = false;  // a phi above every flow where none flowed
  for (const Count& c : counts) stopped_above |= c.phi > top_flow && c.flowed == 0;
  if (!stopped_above) {
    f.reason = "packings flow up to the highest phi run (" + fixed_text(top_flow, 4) + "): half of them flow above it";
    return f;
  }
  // The profile over phi_half (the width at its best for each, over a log
  // grid), scanned in steps of 2e-4 from 0.02 below the window (from the
  // lowest phi where a packing did not flow to the highest where one did,
  // either way round) to 0.02 above it, its crossings then bisected. Where
  // the data show a clean step every width below the gap fits and the
  // profile has a plateau: phi_half is then the plateau's middle (else its
  // peak).
  auto profile = [&](double phi, double* width = nullptr) {
    double best = -std::numeric_limits<double>::infinity();
    for (double lw = std::log(kFlowingFractionMinWidth); lw <= std::log(0.05); lw += 0.05) {
      const double l = log_likelihood(counts, phi, std::exp(lw));
      if (l > best) {
        best = l;
        if (width) *width = std::exp(lw);
      }
    }
    return best;
  };
  const double lo = std::min(lowest_held, top_flow) - 0.02, hi = std::max(lowest_held, top_flow) + 0.02, step = 2e-4;
  const int n_phi = static_cast<int>(std::ceil((hi - lo) / step)) + 1;
  std::vector<double> coarse(n_phi);
  for (int i = 0; i < n_phi; ++i) coarse[i] = profile(lo + i * step);
  const int peak = static_cast<int>(std::max_element(coarse.begin(), coarse.end()) - coarse.begin());
  double peak_phi = lo + peak * step, l_max = coarse[peak];
  for (double phi = peak_phi - step; phi <= peak_phi + step; phi += 1e-5)
    if (const double l = profile(phi); l > l_max) {
      l_max = l;
      peak_phi = phi;
    }
  // The outermost phi, going one way (dir -1 or +1), where the profile is
  // within `drop` of its maximum (a second mode included: outcomes that do
  // not fall monotonically with phi widen the interval, as they should).
  auto edge = [&](double drop, int dir) {
    double in = peak_phi;
    for (int i = 0; i < n_phi; ++i)
      if (coarse[i] >= l_max - drop && (lo + i * step - in) * dir > 0) in = lo + i * step;
    double out = std::clamp(in + dir * step, lo, hi);
    for (int k = 0; k < 30; ++k) {
      const double m = 0.5 * (in + out);
      (profile(m) >= l_max - drop ? in : out) = m;
    }
    return 0.5 * (in + out);
  };
  f.ok = true;
  f.phi_half = 0.5 * (edge(1e-6, -1) + edge(1e-6, +1));
  profile(f.phi_half, &f.width);
  f.phi_lo = edge(0.5, -1);
  f.phi_hi = edge(0.5, +1);
  return f;
}

std::string to_text(const FlowingFraction& f) {
  if (!f.ok) return "not located (" + f.reason + ")";
  return estimate_text(f.phi_half, f.phi_half - f.phi_lo, f.phi_hi - f.phi_half, 4) + ", width " +
         fixed_text(f.width, 4) + " (flowed in " + std::to_string(f.flowed) + " of " + std::to_string(f.runs) +
         " creep runs at " + std::to_string(f.points) + " phi)";
}

}  // namespace jamfarm
