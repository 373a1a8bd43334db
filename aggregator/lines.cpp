#include "aggregator/lines.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "aggregator/pooled_spread.hpp"
#include "aggregator/statistics.hpp"
#include "engine/random.hpp"

namespace jamfarm {

// Every phi where flows were watched: the flows that jammed in the flows'
// total time (t_jam = that time / the jams; a point with a jam is in Flow &
// Jam), and where none jammed, the time that bounds the jamming rate there.
FitData j1_data(const std::vector<PointSummary>& points) {
  std::vector<Count> counts;
  for (const auto& p : points)
    if (p.t_jam_lower_bound > 0) counts.push_back({p.phi, p.t_jam ? p.t_jam->n : 0, p.t_jam_lower_bound});
  return counted_data(std::move(counts));
}

FitData j2_data(const std::vector<PointSummary>& points) {
  std::vector<double> phi;
  std::vector<Estimate> eta;
  for (const auto& p : points)
    if (p.eta && p.eta->value > 0) {
      phi.push_back(p.phi);
      eta.push_back(*p.eta);
    }
  return fit_data(phi, eta);
}

// Delta L measures slip only where the packing does not flow under sigma: a
// cycle through a flowing state travels without bound. Points the creep runs
// place in Flow or Flow & Jam are left out (cycle-only campaigns keep all).
bool holds_under_sigma(const PointSummary& p) { return p.region != Region::flow && p.region != Region::flow_and_jam; }
bool slip_point(const PointSummary& p) { return p.slip && holds_under_sigma(p); }

DeltaLVanishing::DeltaLVanishing(const std::vector<PointSummary>& points, double slip_tolerance) : tol_(slip_tolerance) {
  double lowest_slip = 1;
  for (const auto& p : points) {
    if (!slip_point(p)) continue;
    double& lowest = p.slip->value <= tol_ ? lowest_ : lowest_slip;
    lowest = std::min(lowest, p.phi);
  }
  for (const auto& p : points)
    if (slip_point(p) && p.slip->value <= tol_ && p.phi > lowest_slip) above_slip_ = std::min(above_slip_, p.phi);
}

bool DeltaLVanishing::operator()(const PointSummary& p) const {
  const Estimate& s = *p.slip;
  return s.value <= tol_ || (p.phi > above_slip_ && s.n >= 2 && s.value - s.error <= tol_);
}

FitData j3_data(const std::vector<PointSummary>& points, const DeltaLVanishing& has_vanished, bool& vanished) {
  std::vector<double> phi;
  std::vector<Estimate> slip;
  vanished = false;
  for (const auto& p : points) {
    if (!slip_point(p)) continue;
    if (!has_vanished(p)) {
      phi.push_back(p.phi);
      slip.push_back(*p.slip);
    } else {
      vanished = true;
    }
  }
  return fit_data(phi, slip);
}

namespace {

// The crossover of Delta L from slip to plasticity (SI, Fig. S4): Delta L
// falls steeply while the packing slips, then levels off where plastic
// deformation keeps it above zero. On the logarithmic axis the paper plots
// it on, that is a bend down and then up: the inflection of log Delta L(phi).
// (On a linear axis a falling power law with b > 1 plus a floor is convex
// throughout: an inflection found there is the cubic's own shape.) A weighted
// cubic of log Delta L (errors: the pooled spread between seeds) locates it,
// and only where the cubic describes the data significantly better than a
// straight line (F test, 95%): a Delta L that falls exponentially has no
// crossover, and that is reported, not an inflection.
PowerLaw inflection(const std::vector<PointSummary>& points) {
  PowerLaw out;
  std::vector<const PointSummary*> pts;
  for (const auto& p : points)
    if (slip_point(p) && p.slip->value > 0) pts.push_back(&p);
  out.points = static_cast<int>(pts.size());
  if (pts.size() < kInflectionMinPoints) {
    out.reason = "too few stress-cycle points for the inflection of Delta L: " + std::to_string(pts.size()) + " (need " +
                 std::to_string(kInflectionMinPoints) + ")";
    return out;
  }
  double lo = pts.front()->phi, hi = pts.back()->phi;
  const double mid = 0.5 * (lo + hi), scale = 0.5 * (hi - lo);
  std::vector<double> phi;
  std::vector<Estimate> slip;
  for (const auto* p : pts) {
    phi.push_back(p->phi);
    slip.push_back(*p->slip);
  }
  const FitData d = fit_data(phi, slip);
  const auto n = static_cast<Eigen::Index>(pts.size());
  Eigen::MatrixXd A(n, 4);
  Eigen::VectorXd b(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const double u = (d.phi[k] - mid) / scale, w = d.y[k] / d.err[k];  // 1 / the error of log Delta L
    for (int j = 0; j < 4; ++j) A(i, j) = w * std::pow(u, j);
    b[i] = w * std::log(d.y[k]);
  }
  const Eigen::Vector4d c = A.colPivHouseholderQr().solve(b);
  const Eigen::MatrixXd line = A.leftCols(2);
  const Eigen::Vector2d l = line.colPivHouseholderQr().solve(b);
  const double chi2_cubic = (A * c - b).squaredNorm(), chi2_line = (line * l - b).squaredNorm();
  const double dof = static_cast<double>(n) - 4.0;
  const double F = chi2_cubic > 0 ? 0.5 * (chi2_line - chi2_cubic) / (chi2_cubic / dof) : 1e300;
  if (!(F > f_critical_2(dof))) {
    // The straight line's slope against its error (scaled by the scatter
    // when that exceeds the errors): a line without one is a flat Delta L,
    // plastic throughout (seen: the stress campaign at 5e-3, 0.39 - 0.59 D
    // over 0.6693 - 0.6774), whose crossover from slip lies below them.
    const Eigen::Matrix2d cov = (line.transpose() * line).inverse() * std::max(1.0, chi2_line / (static_cast<double>(n) - 2));
    const bool flat = std::abs(l[1]) < 2 * std::sqrt(cov(1, 1));
    const auto [least, most] = std::minmax_element(d.y.begin(), d.y.end());
    char m[320];
    if (flat)
      std::snprintf(m, sizeof m,
                    "Delta L is flat over the %d cycle points (%.2g - %.2g D, no trend beyond its errors; the cubic "
                    "improves on a line by F = %.2g < %.3g, 95%%): plastic throughout, so the crossover from slip, "
                    "if any, lies below %.4f, the lowest",
                    static_cast<int>(n), *least, *most, F, f_critical_2(dof), lo);
    else
      std::snprintf(m, sizeof m,
                    "Delta L falls exponentially over the %d cycle points (e-fold per %.2g in phi; a straight line in "
                    "log Delta L; the cubic improves on it by F = %.2g < %.3g, 95%%): no crossover from slip to "
                    "plasticity, and no vanishing",
                    static_cast<int>(n), scale / std::abs(l[1]), F, f_critical_2(dof));
    out.reason = m;
    return out;
  }
  if (std::abs(c[3]) < 1e-300) {
    out.reason = "log Delta L(phi) has no inflection (cubic term zero)";
    return out;
  }
  const double u = -c[2] / (3 * c[3]);  // p''(u) = 2 c2 + 6 c3 u
  if (!(std::abs(u) <= 1)) {
    out.reason = "the inflection of log Delta L(phi) falls outside the data";
    return out;
  }
  out.ok = true;
  out.phi_c = mid + scale * u;
  out.chi2_dof = chi2_cubic / std::max(1.0, dof);
  return out;
}

// Why phi_J3 has no point to fit where Delta L vanished at every phi it was
// measured (seen: the demo box, where below the lowest such phi the unloaded
// packings unjam or keep moving): the line lies at or below that phi.
std::string j3_vanished_everywhere(const std::vector<PointSummary>& pts, const LineOptions& o) {
  const double lowest = DeltaLVanishing(pts, o.slip_tolerance).lowest();
  int unjammed = 0, moving = 0;
  for (const auto& p : pts)
    if (p.phi < lowest && holds_under_sigma(p)) {
      unjammed += p.cycles_unjammed;
      moving += p.cycles_not_at_rest;
    }
  std::string why = "Delta L has vanished (<= " + fixed_text(o.slip_tolerance, 3) + " D) at every phi where a cycle "
                    "came to rest jammed, from " + fixed_text(lowest, 4) + ": phi_J3 lies at or below it";
  if (unjammed + moving > 0)
    why += "; below it, where the packing does not flow, " + std::to_string(unjammed) + " cycles came to rest unjammed and " +
           std::to_string(moving) + " did not come to rest (no Delta L)";
  return why;
}

// How phi_J3 is fitted: decided from the data (the inflection when Delta L
// never vanishes), or as the original fit was (the bootstrap keeps it).
enum class J3Method { from_data, power_law, inflection };

LineFit fit_one(Line line, const std::vector<PointSummary>& pts, const LineOptions& o, int runs,
                J3Method method) {
  LineFit f;
  f.line = line;
  f.method = FitMethod::power_law;
  const DeltaLVanishing has_vanished(pts, o.slip_tolerance);  // phi_J3's data and bound
  FitData d;
  CriticalSide side = CriticalSide::above_data;
  if (line == Line::J1) {
    d = j1_data(pts);
    side = CriticalSide::below_data;
  } else if (line == Line::J2) {
    d = j2_data(pts);
  } else {
    bool vanished = false;
    d = j3_data(pts, has_vanished, vanished);
    if (method == J3Method::from_data) method = vanished ? J3Method::power_law : J3Method::inflection;
  }
  const bool use_inflection = line == Line::J3 && method == J3Method::inflection;
  // The bound the definition sets: no steady flow above phi_J2; Delta L = 0 above phi_J3.
  double max_gap = 0.5;
  if (!d.phi.empty() && line != Line::J1) {
    const double edge = *std::max_element(d.phi.begin(), d.phi.end());
    std::optional<double> above;
    for (const auto& p : pts) {
      if (p.phi <= edge) continue;
      const bool stops = line == Line::J2 ? p.creep_runs > 0 && !p.eta : slip_point(p) && has_vanished(p);
      if (stops && (!above || p.phi < *above)) above = p.phi;
    }
    if (above) {
      f.bound = *above;
      max_gap = *above - edge;
    }
  }
  f.data = d;
  f.phi_used = d.phi;
  f.points = static_cast<int>(d.phi.size());
  f.runs = runs;
  PowerLaw p;
  if (use_inflection) {
    f.method = FitMethod::inflection;
    p = inflection(pts);
    f.points = p.points;
  } else {
    p = fit_power_law(d, side, max_gap);
  }
  f.ok = p.ok;
  f.at_bound = p.ok && p.at_bound;
  f.reason = p.reason;
  if (line == Line::J3 && method == J3Method::power_law && d.phi.empty()) f.reason = j3_vanished_everywhere(pts, o);
  f.phi_c = p.phi_c;
  f.exponent = info(line).vanishes ? p.exponent : -p.exponent;  // alpha, gamma quoted positive
  f.amplitude = p.amplitude;
  f.chi2_dof = p.chi2_dof;
  return f;
}

void spread(const std::vector<double>& v, double& err) {
  if (v.size() >= 2) err = mean_std(v).std;
}

// t_jam's divergence lies below the Flow & Jam points, but a power law
// extrapolated further below them than they span, and below every phi the
// creep runs measured, has nothing under it (seen: 0.10 and 0.29 from points
// at 0.57 - 0.62, whose t_jam fell too slowly to show a divergence): such a
// fit is not a location. Applied to the fit of the data only; bootstrap
// replicas that wander as far still widen the error, as they should.
// The lowest phi_J1 that is a location:
double lowest_j1_allowed(const LineFit& f, const std::vector<PointSummary>& pts) {
  const auto [lo, hi] = std::minmax_element(f.data.phi.begin(), f.data.phi.end());
  double measured = *lo;
  for (const auto& q : pts)
    if (q.creep_runs > 0) measured = std::min(measured, q.phi);
  return *lo - std::max(*lo - measured, *hi - *lo);
}

void reject_extrapolated_j1(LineFit& f, const std::vector<PointSummary>& pts) {
  if (!f.ok || f.data.phi.empty()) return;
  const double lowest_allowed = lowest_j1_allowed(f, pts);
  if (f.phi_c >= lowest_allowed) return;
  f.ok = false;
  char b[240];
  std::snprintf(b, sizeof b,
                "the fit puts phi_J1 at %.4f, below %.4f (the Flow & Jam points, from %.4f, extrapolated further "
                "than they span and below every phi measured): t_jam shows no divergence within the data",
                f.phi_c, lowest_allowed, *std::min_element(f.data.phi.begin(), f.data.phi.end()));
  f.reason = b;
}

// A replica of phi_J1's counts drawn from the fit itself: at each phi
// watched, a Poisson count of mean exposure / t_jam(phi) (none below the
// fitted phi_J1), the exposure kept; then fitted as the data were. Such
// replicas show the fit's own bias (correct_j1_bias); a resampling of the
// runs does not (it can only lose the jams of a point, never show one where
// none came; measured: its replicas' mean sits at the fit's).
LineFit j1_replica(const LineFit& fit, const std::vector<PointSummary>& pts, Random& rng) {
  std::vector<Count> counts = fit.data.counts;
  const PowerLaw law{true, "", fit.phi_c, -fit.exponent, fit.amplitude};
  for (Count& c : counts)
    c.events = c.phi > fit.phi_c ? rng.poisson(c.exposure / evaluate(law, c.phi)) : 0;
  LineFit r = fit;
  r.data = counted_data(std::move(counts));
  const PowerLaw p = fit_power_law(r.data, CriticalSide::below_data);
  r.ok = p.ok;
  r.reason = p.reason;
  r.phi_c = p.phi_c;
  r.exponent = -p.exponent;
  r.amplitude = p.amplitude;
  reject_extrapolated_j1(r, pts);  // not a location in the replica either
  return r;
}

// The fit of few counts puts phi_J1 too high (toward the lowest jam: 0.001 -
// 0.003, about one error, on synthetic designs; bench/README.md "How honest
// phi_J1's error is"), and replicas drawn from the fit show the same bias:
// the bootstrap's bias-corrected estimate, 2 phi_J1 - the replicas' mean,
// removes it, unless it would cross the lowest phi where a flow jammed.
// Only where nearly all replicas located it (kJ1BiasReplicas): those that
// see no divergence are mostly the ones that went low, and the mean of the
// rest would overcorrect (seen: 0.5919 for a truth of 0.600 with 35 of 60).
constexpr double kJ1BiasReplicas = 0.8;

void correct_j1_bias(LineFit& f, const std::vector<double>& replicas, int drawn) {
  if (replicas.size() < 2 || f.data.phi.empty() || static_cast<double>(replicas.size()) < kJ1BiasReplicas * drawn)
    return;
  const double corrected = 2 * f.phi_c - mean_std(replicas).mean;
  if (corrected < *std::min_element(f.data.phi.begin(), f.data.phi.end())) f.phi_c = corrected;
}

// Where phi_J1's counts put it when their bootstrap cannot (a replica that
// loses a point's jams cannot be fitted): its 68% and 95% profile intervals
// (the 95% one widen_j1_to_profile found), a range to read, not a location.
std::string j1_profile_text(const LineFit& f, const std::vector<PointSummary>& pts) {
  const ProfileInterval i68 = count_profile_interval(f.data, f.phi_c, lowest_j1_allowed(f, pts), 1.0);
  if (!i68.ok || !f.profile_95) return "";
  return "; the counts' profile deviance puts it in " + fixed_text(i68.lo, 4) + " - " + fixed_text(i68.hi, 4) +
         " (68%), " + fixed_text(f.profile_95->first, 4) + " - " + fixed_text(f.profile_95->second, 4) +
         " (95%; alpha up to 12)";
}

// The error of phi_J1 at least half the longer side of its 95% profile
// interval (count_profile_interval, delta 4), so that two errors reach its
// far end: replicas drawn from a fit that put phi_J1 close under the lowest
// jams with a shallow exponent stay close to it too, and their spread misses
// the steeper laws further below that fit the counts almost as well (seen:
// 0.6043 +- 0.0014 for a truth of 0.5994 on synthetic universes;
// bench/README.md). Such a profile is steep above its least and long below
// it: with a quarter of the interval as the error, 8 - 16% of fixed-design
// draws still lay more than two errors above the truth and almost none
// below (bench/jamfarm_j1_estimator). The interval runs down to the lowest
// phi_J1 the data can locate (lowest_j1_allowed).
void widen_j1_to_profile(LineFit& f, const std::vector<PointSummary>& pts) {
  const ProfileInterval in = count_profile_interval(f.data, f.phi_c, lowest_j1_allowed(f, pts), 4.0);
  if (!in.ok) return;
  const double bootstrap = f.phi_c_err;
  f.error_below_above = std::pair(std::max(bootstrap, 0.5 * (f.phi_c - in.lo)), std::max(bootstrap, 0.5 * (in.hi - f.phi_c)));
  f.phi_c_err = std::max(f.error_below_above->first, f.error_below_above->second);
  f.profile_95 = std::pair(in.lo, in.hi);
}

}  // namespace

ProfiledLaw j1_profiled_law(const LineFit& j1, const std::vector<PointSummary>& points, double phi_c) {
  if (j1.data.phi.empty()) return {};
  return count_profiled_law(j1.data, phi_c, lowest_j1_allowed(j1, points));
}

std::pair<double, double> error_bar(const LineFit& f) {
  return f.error_below_above ? *f.error_below_above : std::pair(f.phi_c_err, f.phi_c_err);
}

std::string phi_text(const LineFit& f) {
  const auto [below, above] = error_bar(f);
  return estimate_text(f.phi_c, below, above, 4);
}

double beyond_data(const LineFit& f) {
  if (!f.ok || f.method == FitMethod::inflection || f.data.phi.empty()) return 0;
  const auto [lo, hi] = std::minmax_element(f.data.phi.begin(), f.data.phi.end());
  return info(f.line).above ? *lo - f.phi_c : f.phi_c - *hi;
}

std::string alpha_held_text(double alpha, const ProfiledLaw& held) {
  const std::string at = "with alpha held at " + fixed_text(alpha, 2) + ": ";
  if (!held.ok) return at + "no phi_J1 within the data's reach fits the counts";
  char p[32];
  std::snprintf(p, sizeof p, "%.2g", p_chi2_one_dof(held.excess));
  return at + "phi_J1 " + fixed_text(held.law.phi_c, 4) + ", costing " + fixed_text(held.excess, 2) +
         " in deviance against alpha free (p = " + p + ")";
}

bool extrapolated(const LineFit& f) {
  return f.ok && f.line != Line::J1 && f.method != FitMethod::inflection && !f.bound;
}

PhaseLines fit_lines(const std::vector<RunRecord>& runs, const LineOptions& o) {
  PhaseLines out;
  if (runs.empty()) {  // e.g. a point an adaptive campaign's spec has just added
    for (LineFit* f : {&out.j1, &out.j2, &out.j3}) f->reason = "no finished runs at this (sigma, mu)";
    return out;
  }
  out.sigma = runs.front().sigma;
  out.mu = runs.front().mu;
  const std::vector<PointSummary> pts = summarize_points(runs, o.aggregate);
  int creep = 0, cycles = 0;
  for (const auto& r : runs) (r.protocol == "cycle" ? cycles : creep) += r.protocol != "modulus";
  out.j1 = fit_one(Line::J1, pts, o, creep, J3Method::from_data);
  reject_extrapolated_j1(out.j1, pts);
  out.j1.jam_time_shape = jam_time_shape(runs, o.aggregate);
  if (!out.j1.data.phi.empty()) {
    const double lowest = lowest_j1_allowed(out.j1, pts);  // the reach of phi_J1's profile
    out.j1.divergence = jam_rate_divergence(out.j1.data, lowest);
    if (o.alpha_held) out.j1.alpha_held = count_law_at_exponent(out.j1.data, -*o.alpha_held, lowest);
  }
  out.j2 = fit_one(Line::J2, pts, o, creep, J3Method::from_data);
  out.j2_flowing = flowing_fraction(pts);
  out.j3 = fit_one(Line::J3, pts, o, cycles, J3Method::from_data);
  out.j3_cusp = pressure_cusp(pts);
  // Bootstrap over seeds: resample the runs of each (point, protocol) group
  // (phi_J1: counts drawn from its fit, j1_replica).
  std::map<std::pair<double, std::string>, std::vector<RunRecord>> groups;
  for (const auto& r : runs) groups[{r.phi, r.protocol}].push_back(r);
  Random rng(mix_seed(o.seed, static_cast<std::uint64_t>(out.sigma * 1e12), static_cast<std::uint64_t>(out.mu * 1e9)));
  std::map<Line, std::vector<double>> pc, ex, am;
  // phi_J1's replicas are drawn from its fit (j1_replica), from a stream of
  // their own: the other lines' replicas stay as they were.
  Random j1_rng(mix_seed(o.seed, static_cast<std::uint64_t>(out.sigma * 1e12), static_cast<std::uint64_t>(out.mu * 1e9) + 1));
  const bool resampled = out.j2.ok || out.j3.ok || out.j3_cusp.ok;  // phi_J1 alone needs no resampling of the runs
  std::vector<double> cusps;
  for (int b = 0; b < o.bootstrap; ++b) {
    std::vector<RunRecord> sample;
    if (resampled)
      for (const auto& [k, g] : groups)
        for (std::size_t n = 0; n < g.size(); ++n)
          sample.push_back(g[std::min(g.size() - 1, static_cast<std::size_t>(rng.uniform() * static_cast<double>(g.size())))]);
    const std::vector<PointSummary> bp = summarize_points(sample, o.aggregate);
    if (out.j3_cusp.ok)
      if (const PressureCusp c = pressure_cusp(bp); c.ok) cusps.push_back(c.phi_c);
    for (LineFit* f : {&out.j1, &out.j2, &out.j3}) {
      if (!f->ok) continue;
      if (f->line == Line::J1) {
        const LineFit r = j1_replica(*f, pts, j1_rng);
        if (!r.ok) continue;
        pc[f->line].push_back(r.phi_c);
        ex[f->line].push_back(r.exponent);
        am[f->line].push_back(r.amplitude);
        continue;
      }
      LineFit r =
          fit_one(f->line, bp, o, 0, f->method == FitMethod::inflection ? J3Method::inflection : J3Method::power_law);
      if (!r.ok) continue;
      // A line held at its bracket, whose replica has no bracket of its own
      // (its top point's seeds drawn so that Delta L no longer vanishes
      // above it), is there extrapolated beyond the data: no location, as
      // the same fit of the data would not be one. Counted, its phi_c of
      // 0.70 - 1.0 had made the error (seen: 0.670 +- 0.057 at mu 0.5, the
      // 8 x 8 x 8 box, from 10 of 200 replicas; the rest within 0.014).
      if (f->at_bound && f->bound && !r.bound) continue;
      pc[f->line].push_back(r.phi_c);
      ex[f->line].push_back(r.exponent);
      am[f->line].push_back(r.amplitude);
    }
  }
  if (out.j3_cusp.ok) {
    PressureCusp& c = out.j3_cusp;
    c.bootstrap_ok = static_cast<int>(cusps.size());
    spread(cusps, c.phi_c_err);
    c.phi_c_err = std::max(c.phi_c_err, c.profile_err);  // (pressure_cusp.hpp: the few seeds' spread)
    if (c.bootstrap_ok < o.bootstrap / 2) {
      c.ok = false;
      c.unstable = true;
      c.reason = "unstable: the fit of the data puts it at " + fixed_text(c.phi_c, 4) + ", but only " +
                 std::to_string(c.bootstrap_ok) + " of " + std::to_string(o.bootstrap) +
                 " bootstrap replicas see a cusp; more seeds needed";
    }
  }
  for (LineFit* f : {&out.j1, &out.j2, &out.j3}) {
    if (!f->ok) continue;
    f->bootstrap_ok = static_cast<int>(pc[f->line].size());
    spread(pc[f->line], f->phi_c_err);
    if (f->line == Line::J1) {
      widen_j1_to_profile(*f, pts);
      correct_j1_bias(*f, pc[f->line], o.bootstrap);
    }
    spread(ex[f->line], f->exponent_err);
    spread(am[f->line], f->amplitude_err);
    // Held at the bracket's end: the data alone place it beyond, the
    // definition at most there; the bracket is the honest error.
    if (f->at_bound && f->bound && !f->data.phi.empty()) {
      const double edge = *std::max_element(f->data.phi.begin(), f->data.phi.end());
      f->phi_c_err = std::max(f->phi_c_err, 0.5 * (*f->bound - edge));
      f->method = FitMethod::power_law_at_bracket;
    }
    if (f->bootstrap_ok < o.bootstrap / 2) {
      f->ok = false;
      f->unstable = true;
      // (the data's own fit said, as a hint of where to look, not a location)
      f->reason = "unstable: the fit of the data gives " + fixed_text(f->phi_c, 4) + " (exponent " +
                  fixed_text(f->exponent, 2) + "), but only " + std::to_string(f->bootstrap_ok) + " of " +
                  std::to_string(o.bootstrap) + " bootstrap replicas converge; more seeds needed";
      if (f->line == Line::J1) f->reason += j1_profile_text(*f, pts);
    }
  }
  return out;
}

}  // namespace jamfarm
