#include "aggregator/pressure_cusp.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <utility>

#include "aggregator/line.hpp"
#include "aggregator/pooled_spread.hpp"
#include "aggregator/statistics.hpp"

namespace jamfarm {

namespace {

struct BrokenLine {
  double chi2 = 0, P_c = 0, below = 0, above = 0;
};

// The weighted least squares of P = P_c + below min(u, 0) + above max(u, 0),
// u = phi - phi_c: linear in its three coefficients once phi_c is given.
BrokenLine broken_line(const FitData& d, double phi_c) {
  const auto n = static_cast<Eigen::Index>(d.phi.size());
  Eigen::MatrixXd A(n, 3);
  Eigen::VectorXd b(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const double u = d.phi[k] - phi_c, w = 1.0 / d.err[k];
    A(i, 0) = w;
    A(i, 1) = w * std::min(u, 0.0);
    A(i, 2) = w * std::max(u, 0.0);
    b[i] = w * d.y[k];
  }
  const Eigen::Vector3d c = A.colPivHouseholderQr().solve(b);
  return {(A * c - b).squaredNorm(), c[0], c[1], c[2]};
}

// A break is a cusp only where P turns up there: the rise above it is
// steeper than whatever P does below (on the plateau P is the shear
// stress's, flat or slowly falling; above, the packing's own compression).
// The scan keeps to such breaks, so that scatter along a long plateau
// cannot put the break where P merely stops falling (seen: 8 x 8 x 8 at
// 5e-4, a break at 0.619 with dP/dphi -0.195 below and 0.008 above, the
// rise at 0.6587 - 0.67 left to the straight part).
bool turns_up(const BrokenLine& f) { return f.above > 0 && f.above > std::abs(f.below); }

// chi2 of the broken line at phi_c, infinite where P does not turn up.
double cusp_chi2(const FitData& d, double phi_c) {
  const BrokenLine f = broken_line(d, phi_c);
  return turns_up(f) ? f.chi2 : std::numeric_limits<double>::infinity();
}

constexpr int kScanSteps = 400;

// The phi_c of least chi2_of(phi_c) over [lo, hi] in kScanSteps steps, and that chi2.
template <class Chi2>
std::pair<double, double> scan(double lo, double hi, Chi2 chi2_of) {
  const double step = (hi - lo) / kScanSteps;
  double best_phi = lo, best = chi2_of(lo);
  for (int i = 1; i <= kScanSteps; ++i)
    if (const double c = chi2_of(lo + i * step); c < best) best = c, best_phi = lo + i * step;
  return {best_phi, best};
}

double straight_line_chi2(const FitData& d) {
  const auto n = static_cast<Eigen::Index>(d.phi.size());
  Eigen::MatrixXd A(n, 2);
  Eigen::VectorXd b(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const double w = 1.0 / d.err[k];
    A(i, 0) = w;
    A(i, 1) = w * (d.phi[k] - d.phi.front());
    b[i] = w * d.y[k];
  }
  const Eigen::Vector2d c = A.colPivHouseholderQr().solve(b);
  return (A * c - b).squaredNorm();
}

}  // namespace

PressureCusp pressure_cusp(const std::vector<PointSummary>& points) {
  PressureCusp out;
  std::vector<double> phi;
  std::vector<Estimate> P;
  for (const PointSummary& p : points)
    if (p.P_jammed) {
      phi.push_back(p.phi);
      P.push_back(*p.P_jammed);
      out.runs += p.P_jammed->n;
    }
  out.points = static_cast<int>(phi.size());
  if (out.points < kPressureCuspMinPoints) {
    out.reason = "too few phi where creep runs jammed: " + std::to_string(out.points) + " (the cusp needs " +
                 std::to_string(kPressureCuspMinPoints) + ")";
    return out;
  }
  out.data = fit_data(phi, P);
  FitData& d = out.data;
  // Errors at least 0.1% of the largest pressure (a point whose P is zero,
  // as in catalogs that record none, would otherwise weigh infinitely).
  double largest = 0;
  for (double y : d.y) largest = std::max(largest, std::abs(y));
  if (!(largest > 0)) {
    out.reason = "no pressure recorded for the jammed runs";
    return out;
  }
  for (double& e : d.err) e = std::max(e, 1e-3 * largest);
  // phi_c scanned between the second and the second-last phi (two points,
  // the break's own included, on each side), 400 steps, then refined by
  // golden section around the best step; only breaks where P turns up.
  const double lo = d.phi[1], hi = d.phi[d.phi.size() - 2], step = (hi - lo) / kScanSteps;
  auto [best_phi, best] = scan(lo, hi, [&](double x) { return cusp_chi2(d, x); });
  char m[240];
  if (!std::isfinite(best)) {
    const BrokenLine f = broken_line(d, scan(lo, hi, [&](double x) { return broken_line(d, x).chi2; }).first);
    std::snprintf(m, sizeof m, "no cusp: P turns up at no break (the best broken line: dP/dphi %.3g below, %.3g above)",
                  f.below, f.above);
    out.reason = m;
    return out;
  }
  double a = std::max(lo, best_phi - step), b = std::min(hi, best_phi + step);
  const double g = 0.5 * (std::sqrt(5.0) - 1);
  for (int k = 0; k < 40; ++k) {
    const double x1 = b - g * (b - a), x2 = a + g * (b - a);
    if (cusp_chi2(d, x1) < cusp_chi2(d, x2)) b = x2;
    else a = x1;
  }
  if (const double mid = 0.5 * (a + b); cusp_chi2(d, mid) < best) best_phi = mid;
  const BrokenLine fit = broken_line(d, best_phi);
  const double dof = static_cast<double>(d.phi.size()) - 4.0, chi2_line = straight_line_chi2(d);
  out.F = fit.chi2 > 0 ? 0.5 * (chi2_line - fit.chi2) / (fit.chi2 / dof) : 1e300;
  out.phi_c = best_phi;
  out.P_c = fit.P_c;
  out.slope_below = fit.below;
  out.slope_above = fit.above;
  if (!(out.F > f_critical_2(dof))) {
    std::snprintf(m, sizeof m,
                  "no cusp: a broken line improves on a straight one by F = %.2g < %.3g (95%%) over the %d phi where "
                  "creep runs jammed",
                  out.F, f_critical_2(dof), out.points);
    out.reason = m;
    return out;
  }
  // The profile's 68% interval, chi2 within one (scaled by chi2/dof when
  // the points scatter more than their errors say) of its least: the edges
  // found by bisection between the least and each end of the scanned range.
  const double rise = std::max(1.0, fit.chi2 / dof);
  auto edge = [&](double end) {
    double in = best_phi, beyond = end;
    if (cusp_chi2(d, end) <= fit.chi2 + rise) return end;
    for (int k = 0; k < 40; ++k) {
      const double mid = 0.5 * (in + beyond);
      (cusp_chi2(d, mid) <= fit.chi2 + rise ? in : beyond) = mid;
    }
    return 0.5 * (in + beyond);
  };
  out.profile_err = 0.5 * (edge(hi) - edge(lo));
  for (double x : d.phi) out.points_above += on_the_rise(x, best_phi);
  if (out.points_above < kPressureCuspPointsAbove) {
    out.few_above = true;
    std::snprintf(m, sizeof m,
                  "the pressure turns up at %.4f, with %d phi above it where creep runs jammed (the rise needs %d)",
                  best_phi, out.points_above, kPressureCuspPointsAbove);
    out.reason = m;
    return out;
  }
  out.ok = true;
  return out;
}

std::string to_text(const PressureCusp& c) {
  if (!c.ok) return "not located (" + c.reason + ")";
  char m[160];
  std::snprintf(m, sizeof m, " (dP/dphi %.3g below, %.3g above; F = %.3g over a straight line; %d phi, %d jammed runs)",
                c.slope_below, c.slope_above, c.F, c.points, c.runs);
  return estimate_text(c.phi_c, c.phi_c_err, 4) + m;
}

}  // namespace jamfarm
