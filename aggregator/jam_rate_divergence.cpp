#include "aggregator/jam_rate_divergence.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "aggregator/line.hpp"
#include "aggregator/statistics.hpp"

namespace jamfarm {

namespace {

// One count's Poisson deviance at expectation mu.
double count_deviance(int k, double mu) {
  if (k == 0) return 2 * mu;
  if (!(mu > 0)) return std::numeric_limits<double>::infinity();
  return 2 * (mu - k + k * std::log(k / mu));
}

struct Exponential {
  bool ok = false;
  double a = 0, b = 0, phi0 = 0;  // rate = exp(a + b (phi - phi0)): t_jam grows e-fold per 1 / b as phi falls
  double deviance = 0;
};

// The rate of most likelihood, a Poisson regression with a log link and the
// flow time as exposure, by Newton's method (its log-likelihood is concave).
Exponential fit_exponential(const std::vector<Count>& counts) {
  Exponential e;
  double events = 0, exposure = 0, phi0 = 0;
  for (const Count& c : counts) {
    events += c.events;
    exposure += c.exposure;
    phi0 += c.phi / static_cast<double>(counts.size());
  }
  e.phi0 = phi0;
  Eigen::Vector2d x(std::log(events / exposure), 0.0);
  auto expected = [&](const Count& c) { return c.exposure * std::exp(x[0] + x[1] * (c.phi - phi0)); };
  for (int it = 0; it < 100; ++it) {
    Eigen::Vector2d gradient = Eigen::Vector2d::Zero();
    Eigen::Matrix2d hessian = Eigen::Matrix2d::Zero();
    for (const Count& c : counts) {
      const Eigen::Vector2d z(1.0, c.phi - phi0);
      const double mu = expected(c);
      gradient += (c.events - mu) * z;
      hessian += mu * z * z.transpose();
    }
    const Eigen::Vector2d step = hessian.ldlt().solve(gradient);
    if (!step.allFinite()) return e;  // every jam at one phi: the rate's slope is unbounded
    x += step;
    if (step.norm() < 1e-12 * (1 + x.norm())) break;
  }
  for (const Count& c : counts) e.deviance += count_deviance(c.events, expected(c));
  e.a = x[0];
  e.b = x[1];
  e.ok = std::isfinite(e.deviance) && e.b > 0;
  return e;
}

}  // namespace

JamRateDivergence jam_rate_divergence(const FitData& j1_counts, double lowest) {
  JamRateDivergence d;
  d.points = static_cast<int>(j1_counts.counts.size());
  for (const Count& c : j1_counts.counts) d.jams += c.events;
  if (j1_counts.phi.size() < 2) {
    d.reason = "flows jammed at " + std::to_string(j1_counts.phi.size()) + " phi (the test needs 2)";
    return d;
  }
  d.law = fit_power_law(j1_counts, CriticalSide::below_data);
  if (!d.law.ok && !d.law.no_divergence) {
    const ProfiledLaw best = count_profile_best(j1_counts, lowest);
    if (!best.ok) {
      d.reason = "no power law of t_jam: " + d.law.reason;
      return d;
    }
    d.law = best.law;
    d.from_profile = true;
    d.profile_lowest = lowest;
  }
  const PowerLaw& p = d.law;
  const Exponential e = fit_exponential(j1_counts.counts);
  if (!e.ok) {
    d.reason = "no exponential t_jam that grows as phi falls fits the counts";
    return d;
  }
  d.exponential_deviance = e.deviance;
  d.efold = 1 / e.b;
  d.phi_ref = e.phi0;
  d.t_jam_ref = std::exp(-e.a);
  // A power law whose fit finds no divergence (phi_J1 run off far below, or
  // a flat t_jam) has the exponential as its best: nothing is lost.
  // Nor is a law whose t_jam is flat or falls as phi falls (alpha <= 0,
  // seen at the profile's least of 4 jams in 13 phi).
  d.power_law_found_none = !p.ok || p.exponent >= 0;
  d.power_law_deviance = d.power_law_found_none ? e.deviance : p.deviance;
  d.deviance_lost = e.deviance - d.power_law_deviance;
  d.p_no_divergence = p_chi2_one_dof(d.deviance_lost);
  d.ok = true;
  return d;
}

std::string to_text(const JamRateDivergence& d) {
  if (!d.ok) return "no divergence test: " + d.reason;
  std::ostringstream os;
  const std::string reach = "alpha up to 12 and phi_J1 down to " + fixed_text(d.profile_lowest, 4);
  if (d.power_law_found_none && d.law.ok) {
    os << "no divergence: the power law of most likelihood"
       << (d.from_profile ? " (its profile's least within " + reach + "; its free fit did not settle)" : "")
       << " has t_jam flat or falling as phi falls (alpha " << fixed_text(-d.law.exponent, 2) << ")";
    return os.str();
  }
  if (d.power_law_found_none) {
    os << "no divergence: the power law's fit finds none, an exponential t_jam fits (e-fold per "
       << fixed_text(d.efold, 4) << " in phi)";
    return os.str();
  }
  if (d.from_profile && d.deviance_lost <= 0) {
    os << "no divergence: an exponential t_jam (e-fold per " << fixed_text(d.efold, 4)
       << " in phi) fits the counts better than every power law with " << reach << " (its free fit did not settle)";
    return os.str();
  }
  os << "divergence over an exponential t_jam (e-fold per " << fixed_text(d.efold, 4) << " in phi): deviance "
     << fixed_text(std::max(0.0, d.deviance_lost), 2) << " lower, p "
     << (d.p_no_divergence < 1e-3 ? "< 0.001" : "= " + fixed_text(d.p_no_divergence, d.p_no_divergence < 0.01 ? 3 : 2))
     << (d.p_no_divergence < 0.05 ? "" : " (not significant at 95%)");
  if (d.from_profile)
    os << "; the power law at its profile's least (phi_J1 " << fixed_text(d.law.phi_c, 4) << ", alpha "
       << fixed_text(-d.law.exponent, 2) << (d.law.at_bound ? ", at the profile's reach" : "") << "; within " << reach
       << "): its free fit did not settle";
  return os.str();
}

}  // namespace jamfarm
