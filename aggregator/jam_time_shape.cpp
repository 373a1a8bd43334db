#include "aggregator/jam_time_shape.hpp"

#include <cmath>
#include <map>
#include <sstream>

#include "aggregator/line.hpp"
#include "aggregator/statistics.hpp"

namespace jamfarm {

namespace {

struct Flow {
  double t;     // tau: when it jammed, or how long it was watched
  bool jammed;
};

// The log-likelihood at shape k with every phi's scale at its maximum:
// lambda^k = (sum of t^k) / jams, so each phi gives
// n log k - n log(sum t^k / n) + (k - 1) sum over jams of log t - n.
double profile_log_likelihood(const std::map<double, std::vector<Flow>>& by_phi, double k) {
  double l = 0;
  for (const auto& [phi, flows] : by_phi) {
    double n = 0, sum_tk = 0, sum_log = 0;
    for (const Flow& f : flows) {
      sum_tk += std::pow(f.t, k);
      if (f.jammed) {
        n += 1;
        sum_log += std::log(f.t);
      }
    }
    l += n * std::log(k) - n * std::log(sum_tk / n) + (k - 1) * sum_log - n;
  }
  return l;
}

// Where the likelihood has fallen by `drop` from its maximum at k_best,
// between k_best and `towards` (bisection; `towards` if it never falls so far).
double where_it_falls(const std::map<double, std::vector<Flow>>& by_phi, double k_best, double l_best, double drop,
                      double towards) {
  auto below = [&](double k) { return l_best - profile_log_likelihood(by_phi, k) > drop; };
  if (!below(towards)) return towards;
  double in = k_best, out = towards;
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (in + out);
    (below(mid) ? out : in) = mid;
  }
  return 0.5 * (in + out);
}

}  // namespace

JamTimeShape jam_time_shape(const std::vector<RunRecord>& runs, const AggregateOptions& o) {
  JamTimeShape s;
  std::map<double, std::vector<Flow>> by_phi;
  for (const RunRecord& r : runs) {
    if (r.protocol != "creep" || (r.ordered && !o.include_ordered)) continue;
    if (r.regime == "flow_then_jam" && r.t_jam && *r.t_jam > 0) by_phi[r.phi].push_back({*r.t_jam, true});
    else if (r.regime == "flow" && r.t_end > 0) by_phi[r.phi].push_back({r.t_end, false});
  }
  for (auto it = by_phi.begin(); it != by_phi.end();) {
    int jams = 0;
    for (const Flow& f : it->second) jams += f.jammed;
    if (jams == 0) {
      it = by_phi.erase(it);  // no jam: its scale is unbounded, it says nothing of k
      continue;
    }
    ++s.points;
    s.jams += jams;
    s.flows += static_cast<int>(it->second.size());
    ++it;
  }
  if (s.jams < kJamTimeShapeMinJams) {
    s.reason = std::to_string(s.jams) + " flows jammed (the shape needs " + std::to_string(kJamTimeShapeMinJams) + ")";
    return s;
  }
  // The maximum over log k: a scan, then golden-section refinement.
  constexpr double kLo = 0.05, kHi = 20;
  double best = 1, l_best = profile_log_likelihood(by_phi, 1);
  for (double lk = std::log(kLo); lk <= std::log(kHi); lk += 0.05) {
    const double l = profile_log_likelihood(by_phi, std::exp(lk));
    if (l > l_best) {
      l_best = l;
      best = std::exp(lk);
    }
  }
  double a = best * std::exp(-0.05), b = best * std::exp(0.05);
  const double g = 0.5 * (std::sqrt(5.0) - 1);
  for (int i = 0; i < 80; ++i) {
    const double c = b - g * (b - a), d = a + g * (b - a);
    if (profile_log_likelihood(by_phi, c) > profile_log_likelihood(by_phi, d))
      b = d;
    else
      a = c;
  }
  s.shape = 0.5 * (a + b);
  l_best = profile_log_likelihood(by_phi, s.shape);
  s.shape_lo = where_it_falls(by_phi, s.shape, l_best, 0.5, kLo);
  s.shape_hi = where_it_falls(by_phi, s.shape, l_best, 0.5, kHi);
  const double ratio = std::max(0.0, 2 * (l_best - profile_log_likelihood(by_phi, 1)));
  s.p_exponential = p_chi2_one_dof(ratio);
  s.ok = true;
  return s;
}

std::string to_text(const JamTimeShape& s) {
  if (!s.ok) return "no Weibull shape: " + s.reason;
  std::ostringstream os;
  os << "Weibull shape " << fixed_text(s.shape, 2) << " (" << fixed_text(s.shape_lo, 2) << " - "
     << fixed_text(s.shape_hi, 2) << "), exponential p = " << fixed_text(s.p_exponential, 2) << " (" << s.jams
     << " jams of " << s.flows << " flows at " << s.points << " phi)";
  return os.str();
}

}  // namespace jamfarm
