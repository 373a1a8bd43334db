#include "aggregator/power_law_fit.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <unsupported/Eigen/LevenbergMarquardt>
#include <unsupported/Eigen/NumericalDiff>

namespace jamfarm {

namespace {

constexpr int kMaxEvaluations = 2000;  // of the residuals, by Levenberg-Marquardt
constexpr double kDevianceCap = 1e200;  // one count's deviance at most (finite, summable)
constexpr int kStartingGaps = 80;        // the starts scan gaps 1e-4 .. top in this many log steps

// The k-th of n + 1 values spaced evenly in log from lo (k = 0) to hi (k = n).
double log_spaced(double lo, double hi, int k, int n) {
  return std::exp(std::log(lo) + (std::log(hi) - std::log(lo)) * k / static_cast<double>(n));
}

// The k-th gap of the starts' scan, from 1e-4 (k = 0) to top (k = kStartingGaps).
double starting_gap(int k, double top) { return log_spaced(1e-4, top, k, kStartingGaps); }

struct Prepared {
  std::vector<double> phi, logy, w;  // w = 1 / sigma_log
  std::vector<Count> counts;          // FitData's, those watched at all (empty: not counts)
  double edge;                        // the data point nearest phi_c
  double sign;                        // +1: phi_c below the data, -1: above
  double max_gap;                     // the gap stays below it: gap = max_gap / (1 + max_gap / exp(q))
  double gap(double q) const { return max_gap / (1.0 + max_gap * std::exp(-q)); }
  double phi_c(double q) const { return edge - sign * gap(q); }
  // The q of a gap (its inverse), for the starting grid.
  double q_of(double g) const { return std::log(g / (1.0 - g / max_gap)); }
};

// Residuals, x = (a, p, q), y(phi) = exp(a) |phi - phi_c|^p:
// r_i = w_i (log y_i - a - p log|phi_i - phi_c|), or, for counts, the
// Poisson deviance residual of k_i events where mu_i = exposure_i / y(phi_i)
// are expected, mu_i = 0 where the law is not defined (beyond phi_c on the
// wrong side: only a count of none can be there, and it costs nothing).
struct Residuals : Eigen::DenseFunctor<double> {
  const Prepared& d;
  explicit Residuals(const Prepared& data)
      : Eigen::DenseFunctor<double>(3, static_cast<int>(data.counts.empty() ? data.phi.size() : data.counts.size())),
        d(data) {}
  int operator()(const Eigen::VectorXd& x, Eigen::VectorXd& r) const {
    const double pc = d.phi_c(x[2]);
    if (d.counts.empty()) {
      for (std::size_t i = 0; i < d.phi.size(); ++i)
        r[static_cast<Eigen::Index>(i)] = d.w[i] * (d.logy[i] - x[0] - x[1] * std::log(std::abs(d.phi[i] - pc)));
      return 0;
    }
    for (std::size_t i = 0; i < d.counts.size(); ++i) {
      const Count& c = d.counts[i];
      const double signed_gap = (c.phi - pc) * d.sign;  // > 0 where the law is defined
      const double k = c.events;
      // In logs, and capped: an expected count that overflows (or vanishes
      // against events) costs the cap, never the NaN that once read as a
      // perfect fit (an exponent of 270 with phi_c 2e-8 below the lowest jam).
      const double log_mu = signed_gap > 0 ? std::log(c.exposure) - x[0] - x[1] * std::log(signed_gap)
                                           : -std::numeric_limits<double>::infinity();
      const double mu = std::exp(log_mu);
      const double dev = k > 0 ? 2.0 * (mu - k + k * (std::log(k) - log_mu)) : 2.0 * mu;
      const double capped = dev < kDevianceCap ? std::max(0.0, dev) : kDevianceCap;
      r[static_cast<Eigen::Index>(i)] = (mu > k ? 1.0 : -1.0) * std::sqrt(capped);
    }
    return 0;
  }
  // Rows that count as data for the fit's degrees of freedom: all of them,
  // or of counts those where the law is defined.
  int counted(const Eigen::VectorXd& x) const {
    if (d.counts.empty()) return static_cast<int>(d.phi.size());
    const double pc = d.phi_c(x[2]);
    int n = 0;
    for (const Count& c : d.counts) n += (c.phi - pc) * d.sign > 0;
    return n;
  }
};

// Weighted linear fit of log y against log gap at a fixed phi_c.
double linear_fit(const Prepared& d, double pc, double& a, double& p) {
  Eigen::MatrixXd A(d.phi.size(), 2);
  Eigen::VectorXd b(d.phi.size());
  for (std::size_t i = 0; i < d.phi.size(); ++i) {
    const auto r = static_cast<Eigen::Index>(i);
    A(r, 0) = d.w[i];
    A(r, 1) = d.w[i] * std::log(std::abs(d.phi[i] - pc));
    b[r] = d.w[i] * d.logy[i];
  }
  const Eigen::Vector2d s = A.colPivHouseholderQr().solve(b);
  a = s[0];
  p = s[1];
  return (A * s - b).squaredNorm();
}

// The sum of the squared residuals (a deviance, for counts); infinite when
// one is not finite.
double deviance(const Residuals& f, const Eigen::VectorXd& x) {
  Eigen::VectorXd r(f.values());
  f(x, r);
  return r.allFinite() ? r.squaredNorm() : std::numeric_limits<double>::infinity();
}

// The deviance of counts at exponent p and gap parameter q, with the
// amplitude that makes the expected events total the observed ones (the
// deviance's own least over it); infinite where the law covers no count.
double deviance_at(const Prepared& d, const Residuals& f, double p, double q, double events, Eigen::VectorXd& x) {
  const double pc = d.phi_c(q);
  double exposure = 0;  // sum of T_i gap_i^-p where the law is defined
  for (const Count& c : d.counts)
    if ((c.phi - pc) * d.sign > 0) exposure += c.exposure * std::exp(-p * std::log((c.phi - pc) * d.sign));
  if (!(exposure > 0)) return std::numeric_limits<double>::infinity();
  x << std::log(exposure / events), p, q;
  return deviance(f, x);
}

double total_events(const Prepared& d) {
  double events = 0;
  for (const Count& c : d.counts) events += c.events;
  return events;
}

// A start for counts from the deviance itself: the least over the starting
// gaps (1e-4 up to `top`) and exponents -6 to 1 (step 0.25).
bool start_on_deviance(const Prepared& d, const Residuals& f, double top, Eigen::VectorXd& start) {
  const double events = total_events(d);
  if (!(events > 0)) return false;
  Eigen::VectorXd trial(3);
  double best = std::numeric_limits<double>::infinity();
  for (int k = 0; k <= kStartingGaps; ++k) {
    const double q = d.q_of(starting_gap(k, top));
    for (double p = -6.0; p <= 1.0 + 1e-9; p += 0.25)
      if (const double dev = deviance_at(d, f, p, q, events, trial); dev < best) best = dev, start = trial;
  }
  return best < std::numeric_limits<double>::infinity();
}

// Whether the fit's exponent lies more than two standard errors from zero,
// the errors from the Jacobian at the fit (Gauss-Newton covariance, scaled
// by chi2/dof when the scatter exceeds the errors).
bool exponent_resolved(Eigen::NumericalDiff<Residuals>& nd, const Eigen::VectorXd& x, double chi2_dof) {
  Eigen::MatrixXd jac(nd.values(), 3);
  nd.df(x, jac);
  const Eigen::Matrix3d info = jac.transpose() * jac;
  Eigen::FullPivLU<Eigen::Matrix3d> lu(info);
  if (!lu.isInvertible()) return false;
  const double var = lu.inverse()(1, 1) * std::max(1.0, chi2_dof);
  return var > 0 && std::abs(x[1]) > 2 * std::sqrt(var);
}

// The least of f over [a, b] that 40 steps of golden-section search find
// (f unimodal there: the neighbours of a grid's best).
template <class F>
double golden_section(double a, double b, F&& f) {
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  double c = b - g * (b - a), e = a + g * (b - a), fc = f(c), fe = f(e);
  for (int k = 0; k < 40; ++k) {
    if (fc < fe) {
      b = e, e = c, fe = fc;
      c = b - g * (b - a), fc = f(c);
    } else {
      a = c, c = e, fc = fe;
      e = a + g * (b - a), fe = f(e);
    }
  }
  return std::min(fc, fe);
}

// The least deviance of counts at a fixed phi_c (gap parameter q) over the
// exponent: a grid from -12 to 1, then golden-section refinement; the law
// that has it in `law` (a, p, q) when asked.
constexpr double kSteepestExponent = -12;
double profile_deviance(const Prepared& d, const Residuals& f, double q, double events,
                        Eigen::VectorXd* law = nullptr) {
  Eigen::VectorXd x(3);
  double least = std::numeric_limits<double>::infinity();
  auto at = [&](double p) {
    const double v = deviance_at(d, f, p, q, events, x);
    if (law && v < least) least = v, *law = x;
    return v;
  };
  constexpr double kLow = kSteepestExponent, kHigh = 1, kStep = 0.25;
  double best_p = kLow, best = std::numeric_limits<double>::infinity();
  for (double p = kLow; p <= kHigh + 1e-9; p += kStep)
    if (const double v = at(p); v < best) best = v, best_p = p;
  return std::min(best, golden_section(std::max(kLow, best_p - kStep), std::min(kHigh, best_p + kStep), at));
}

// Counts prepared for the profile (phi_c below the data, the gap up to 0.5),
// those watched at all; false when no event came.
bool prepare_profile(const FitData& data, Prepared& d, double& events) {
  if (data.counts.empty() || data.phi.empty()) return false;
  d.sign = 1.0;
  d.edge = *std::min_element(data.phi.begin(), data.phi.end());
  d.max_gap = 0.5;
  for (const Count& c : data.counts)
    if (c.exposure > 0) d.counts.push_back(c);
  events = total_events(d);
  return events > 0;
}

// The profile's scan: phi_c on a log scale of the gap, from 1e-5 below the
// edge down to `lowest` (falling with k), and the deviance at each.
constexpr int kProfileSteps = 240;
double scan_gap(const Prepared& d, double lowest, int k) { return log_spaced(1e-5, d.edge - lowest, k, kProfileSteps); }
void profile_scan(const Prepared& d, const Residuals& f, double events, double lowest, std::vector<double>& pcs,
                  std::vector<double>& devs) {
  for (int k = 0; k <= kProfileSteps; ++k) {
    const double g = scan_gap(d, lowest, k);
    pcs.push_back(d.edge - g);
    devs.push_back(profile_deviance(d, f, d.q_of(g), events));
  }
}

// The counts prepared for the profile and its scan down to `lowest`.
struct ScannedProfile {
  Prepared d;
  double events = 0;
  std::vector<double> pcs, devs;
};
// False when no event came or `lowest` is not below the data.
bool scan_profile(const FitData& data, double lowest, ScannedProfile& s) {
  if (!prepare_profile(data, s.d, s.events) || !(lowest < s.d.edge)) return false;
  profile_scan(s.d, Residuals(s.d), s.events, lowest, s.pcs, s.devs);
  return true;
}

// A least the scan found at its k-th gap, refined between its neighbours:
// golden section of at(log gap).
template <class F>
void refine_between_scan_neighbours(const Prepared& d, double lowest, int k, F&& at) {
  golden_section(std::log(scan_gap(d, lowest, std::max(0, k - 1))),
                 std::log(scan_gap(d, lowest, std::min(kProfileSteps, k + 1))), at);
}

}  // namespace

ProfileInterval count_profile_interval(const FitData& data, double phi_c, double lowest, double delta) {
  ProfileInterval out;
  Prepared d;
  double events = 0;
  if (!prepare_profile(data, d, events) || !(phi_c < d.edge) || !(lowest < phi_c)) return out;
  Residuals f(d);
  std::vector<double> pcs, devs;
  profile_scan(d, f, events, lowest, pcs, devs);
  const double least = std::min(*std::min_element(devs.begin(), devs.end()),
                                profile_deviance(d, f, d.q_of(d.edge - phi_c), events));
  if (!std::isfinite(least)) return out;
  // The contiguous run of the scan within delta around phi_c (the scan's
  // phi_c fall with k: those above it first).
  const std::size_t n = pcs.size();
  std::size_t first_below = 0;
  while (first_below < n && pcs[first_below] > phi_c) ++first_below;
  out.lo = out.hi = phi_c;
  for (std::size_t k = first_below; k-- > 0 && devs[k] - least <= delta;) out.hi = pcs[k];
  std::size_t k = first_below;
  for (; k < n && devs[k] - least <= delta; ++k) out.lo = pcs[k];
  out.ok = true;
  return out;
}

ProfiledLaw count_profiled_law(const FitData& data, double phi_c, double lowest) {
  ProfiledLaw out;
  Prepared d;
  double events = 0;
  if (!prepare_profile(data, d, events) || !(phi_c < d.edge) || !(lowest < d.edge)) return out;
  Residuals f(d);
  std::vector<double> pcs, devs;
  profile_scan(d, f, events, std::min(lowest, phi_c), pcs, devs);
  Eigen::VectorXd x(3);
  const double held = profile_deviance(d, f, d.q_of(d.edge - phi_c), events, &x);
  const double least = std::min(*std::min_element(devs.begin(), devs.end()), held);
  if (!std::isfinite(held)) return out;
  out.ok = true;
  out.law.ok = true;
  out.law.phi_c = phi_c;
  out.law.exponent = x[1];
  out.law.amplitude = std::exp(x[0]);
  out.excess = held - least;
  return out;
}

ProfiledLaw count_law_at_exponent(const FitData& data, double exponent, double lowest) {
  ProfiledLaw out;
  ScannedProfile scan;
  if (!scan_profile(data, lowest, scan)) return out;
  const Prepared& d = scan.d;
  const double events = scan.events;
  const std::vector<double>& devs = scan.devs;
  Residuals f(d);
  const double least = *std::min_element(devs.begin(), devs.end());
  // phi_c over the profile's log scale of the gap, then refined between the
  // neighbours of the best.
  Eigen::VectorXd x(3), best_x(3);
  double held = std::numeric_limits<double>::infinity();
  auto at = [&](double log_gap) {
    const double v = deviance_at(d, f, exponent, d.q_of(std::exp(log_gap)), events, x);
    if (v < held) held = v, best_x = x;
    return v;
  };
  int best_k = 0;
  for (int k = 0; k <= kProfileSteps; ++k)
    if (const double v = at(std::log(scan_gap(d, lowest, k))); v <= held) best_k = k;
  if (!std::isfinite(held) || !std::isfinite(least)) return out;
  refine_between_scan_neighbours(d, lowest, best_k, at);
  out.ok = true;
  out.law.ok = true;
  out.law.phi_c = d.phi_c(best_x[2]);
  out.law.exponent = exponent;
  out.law.amplitude = std::exp(best_x[0]);
  out.law.deviance = held;
  out.law.points = static_cast<int>(data.phi.size());
  out.excess = std::max(0.0, held - least);
  return out;
}

ProfiledLaw count_profile_best(const FitData& data, double lowest) {
  ProfiledLaw out;
  ScannedProfile scan;
  if (!scan_profile(data, lowest, scan)) return out;
  const Prepared& d = scan.d;
  const double events = scan.events;
  const std::vector<double>& devs = scan.devs;
  Residuals f(d);
  const auto best = std::min_element(devs.begin(), devs.end());
  if (!std::isfinite(*best)) return out;
  // Refined between the scan's neighbours of its best, in log gap.
  const int k = static_cast<int>(best - devs.begin());
  Eigen::VectorXd x(3), best_x(3);
  double least = std::numeric_limits<double>::infinity();
  auto at = [&](double log_gap) {
    const double v = profile_deviance(d, f, d.q_of(std::exp(log_gap)), events, &x);
    if (v < least) least = v, best_x = x;
    return v;
  };
  at(std::log(scan_gap(d, lowest, k)));
  refine_between_scan_neighbours(d, lowest, k, at);
  out.ok = true;
  out.law.ok = true;
  out.law.phi_c = d.phi_c(best_x[2]);
  out.law.exponent = best_x[1];
  out.law.amplitude = std::exp(best_x[0]);
  out.law.deviance = least;
  out.law.points = static_cast<int>(data.phi.size());
  out.law.at_bound = k == kProfileSteps || best_x[1] < kSteepestExponent + 0.01;
  return out;
}

FitData counted_data(std::vector<Count> counts) {
  FitData d;
  for (const Count& c : counts)
    if (c.events > 0 && c.exposure > 0) {
      d.phi.push_back(c.phi);
      d.y.push_back(c.exposure / c.events);
      d.err.push_back(d.y.back() / std::sqrt(static_cast<double>(c.events)));
    }
  d.counts = std::move(counts);
  return d;
}

PowerLaw fit_power_law(const FitData& data, CriticalSide side, double max_gap) {
  PowerLaw out;
  out.points = static_cast<int>(data.phi.size());
  if (data.phi.size() < kPowerLawMinPoints) {
    out.reason = "too few points: " + std::to_string(data.phi.size()) + " (a fit of phi_c, exponent and amplitude needs " +
                 std::to_string(kPowerLawMinPoints) + ")";
    return out;
  }
  Prepared d;
  d.max_gap = std::max(max_gap, 2e-4);
  d.sign = side == CriticalSide::below_data ? 1.0 : -1.0;
  d.edge = side == CriticalSide::below_data ? *std::min_element(data.phi.begin(), data.phi.end())
                                            : *std::max_element(data.phi.begin(), data.phi.end());
  for (std::size_t i = 0; i < data.phi.size(); ++i) {
    if (!(data.y[i] > 0) || !(data.err[i] > 0)) {
      out.reason = "a point has y <= 0 or no error";
      return out;
    }
    d.phi.push_back(data.phi[i]);
    d.logy.push_back(std::log(data.y[i]));
    d.w.push_back(1.0 / std::max(data.err[i] / data.y[i], 1e-3));
  }
  for (const Count& c : data.counts)
    if (c.exposure > 0) d.counts.push_back(c);
  // Start: the best linear fit over a grid of gaps from 1e-4 to 0.3 (or the bound).
  double best = std::numeric_limits<double>::infinity(), q0 = 0, a0 = 0, p0 = 0;
  const double top = std::min(0.3, 0.999 * d.max_gap);
  for (int k = 0; k <= kStartingGaps; ++k) {
    const double g = starting_gap(k, top);
    const double q = d.q_of(g);
    double a, p;
    const double c2 = linear_fit(d, d.phi_c(q), a, p);
    if (c2 < best) {
      best = c2;
      q0 = q;
      a0 = a;
      p0 = p;
    }
  }
  Eigen::VectorXd x(3);
  x << a0, p0, q0;
  Residuals f(d);
  Eigen::NumericalDiff<Residuals> nd(f);
  Eigen::LevenbergMarquardt<Eigen::NumericalDiff<Residuals>> lm(nd);
  lm.setMaxfev(kMaxEvaluations);
  auto status = lm.minimize(x);
  // Counts: the linear start sees only the phi with events, not the flows
  // that never jammed, and may lead Levenberg-Marquardt onto the edge, where
  // the gap's parameter has no gradient. Where the fit ends there (or does
  // not settle), a second start is sought on the deviance itself, over the
  // same gaps and a grid of exponents (the amplitude making the expected
  // events total the observed ones), and the fit that ends with the smaller
  // deviance is kept. (Only then: it costs ~10x a fit, in every bootstrap
  // replica.)
  const bool on_edge = !x.allFinite() || d.gap(x[2]) < 1e-4 ||
                       status == Eigen::LevenbergMarquardtSpace::TooManyFunctionEvaluation;
  if (!d.counts.empty() && on_edge) {
    Eigen::VectorXd start(3);
    if (start_on_deviance(d, f, top, start)) {
      Eigen::LevenbergMarquardt<Eigen::NumericalDiff<Residuals>> second(nd);
      second.setMaxfev(kMaxEvaluations);
      const auto second_status = second.minimize(start);
      const bool usable = second_status != Eigen::LevenbergMarquardtSpace::ImproperInputParameters && start.allFinite();
      if (usable && (!x.allFinite() || deviance(f, start) < deviance(f, x))) x = start, status = second_status;
    }
  }
  // Held at a bound the gap's parameter runs off to infinity: that is the answer, not a failure.
  const bool ran_to_bound = max_gap < 0.5 && x.allFinite() && d.gap(x[2]) > 0.98 * d.max_gap;
  if (status == Eigen::LevenbergMarquardtSpace::ImproperInputParameters ||
      (status == Eigen::LevenbergMarquardtSpace::TooManyFunctionEvaluation && !ran_to_bound) || !x.allFinite()) {
    out.reason = status == Eigen::LevenbergMarquardtSpace::TooManyFunctionEvaluation
                     ? "the fit did not converge (" + std::to_string(kMaxEvaluations) +
                           " evaluations without settling: these points do not pin phi_c, exponent and amplitude together)"
                     : "the fit did not converge (Levenberg-Marquardt status " + std::to_string(static_cast<int>(status)) + ")";
    return out;
  }
  if (d.gap(x[2]) > 0.49) {
    out.reason = "the fit puts phi_c more than 0.5 away from the data: no divergence seen";
    out.no_divergence = true;
    return out;
  }
  Eigen::VectorXd r(f.values());
  f(x, r);
  const double chi2_dof = r.squaredNorm() / std::max<double>(1.0, static_cast<double>(f.counted(x)) - 3.0);
  // The other way to see none: phi_c run onto the nearest point itself, the
  // "law" being that one point against a flat rest (seen: the demo's phi_J1
  // 2.3e-5 below its lowest jam, alpha 0.31 +- 0.81). phi is placed on a
  // 1e-4 grid: within 1e-4, a divergence is seen only if its exponent is,
  // i.e. lies two standard errors from zero; a flow measured just below a
  // real phi_J2 sits that close (the synthetic grids of bench/README.md,
  // gamma 0.75, whose fits this rule had refused).
  if (d.gap(x[2]) < 1e-4 && !exponent_resolved(nd, x, chi2_dof)) {
    char b[160];
    std::snprintf(b, sizeof b, "the fit puts phi_c on the nearest point itself (exponent %.2g): no divergence seen",
                  std::abs(x[1]));
    out.reason = b;
    out.no_divergence = true;
    return out;
  }
  out.at_bound = d.gap(x[2]) > 0.98 * d.max_gap;
  out.ok = true;
  out.amplitude = std::exp(x[0]);
  out.exponent = x[1];
  out.phi_c = d.phi_c(x[2]);
  out.chi2_dof = chi2_dof;
  out.deviance = r.squaredNorm();
  return out;
}

double evaluate(const PowerLaw& f, double phi) { return f.amplitude * std::pow(std::abs(phi - f.phi_c), f.exponent); }

}  // namespace jamfarm
