#pragma once
// The three lines of the phase diagram at one (sigma, mu):
//   phi_J1 from t_jam = A (phi - phi_J1)^-alpha   (points in the Flow & Jam region)
//   phi_J2 from eta   = B (phi_J2 - phi)^-gamma   (points with steady flow)
//   phi_J3 from Delta L = C (phi_J3 - phi)^beta   (cycles with Delta L > slip_tolerance
//          at points that do not flow under sigma, when Delta L vanishes
//          within the data), or else, where plasticity
//          keeps Delta L > 0, the inflection point of Delta L(phi) (a cubic fit).
// Errors by bootstrap over seeds: the runs of every point are resampled with
// replacement, the points summarised and the line fitted again.
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "aggregator/flowing_fraction.hpp"
#include "aggregator/jam_rate_divergence.hpp"
#include "aggregator/jam_time_shape.hpp"
#include "aggregator/line.hpp"
#include "aggregator/points.hpp"
#include "aggregator/power_law_fit.hpp"
#include "aggregator/pressure_cusp.hpp"

namespace jamfarm {

struct LineOptions {
  int bootstrap = 200;             // replicas
  double slip_tolerance = 0.01;    // D: Delta L below this has vanished
  std::uint64_t seed = 1;
  AggregateOptions aggregate;
  // phi_J1 fitted again with alpha held here (another work's: the paper's
  // 1.75), LineFit::alpha_held. Unset: not fitted.
  std::optional<double> alpha_held;
};

struct LineFit {
  Line line = Line::J1;
  FitMethod method = FitMethod::power_law;
  bool ok = false;
  std::string reason;     // what is missing, when !ok
  double phi_c = 0, phi_c_err = 0;
  double exponent = 0, exponent_err = 0;  // alpha, gamma (both > 0 as quoted) or beta
  double amplitude = 0, amplitude_err = 0;
  double chi2_dof = 0;
  // Where the line's definition bounds it by the data (phi_J2 below the
  // lowest phi that never flows, phi_J3 below the lowest where Delta L has
  // vanished), the bracket; a fit that would cross it is held there, and its
  // error is then at least half the bracket.
  std::optional<double> bound;
  bool at_bound = false;
  // phi_J1: the 95% interval of its counts' profile deviance (lo, hi), whose
  // longer side sets the error at least (aggregator/lines.cpp): a fit of few
  // jams is pinned from above and loose below, and this says how.
  std::optional<std::pair<double, double>> profile_95;
  // phi_J1 with a profile: its error below and above phi_c, each the larger
  // of the bootstrap's and half that side of profile_95 (phi_c_err is the
  // larger of the two). error_bar() reads it.
  std::optional<std::pair<double, double>> error_below_above;
  // phi_J1: whether its flows jam at a constant rate, as its t_jam assumes
  // (jam_time_shape.hpp); set whenever flows jammed, located or not.
  std::optional<JamTimeShape> jam_time_shape;
  // phi_J1: whether its counts ask for a divergence at all, against a t_jam
  // that only grows exponentially (jam_rate_divergence.hpp); set whenever
  // flows jammed, located or not.
  std::optional<JamRateDivergence> divergence;
  // phi_J1 with alpha held at LineOptions::alpha_held (count_law_at_exponent,
  // phi_J1 sought down to the lowest the data can locate): the phi_J1 its
  // counts then give and its deviance above alpha free; set when asked and
  // flows jammed.
  std::optional<ProfiledLaw> alpha_held;
  int points = 0, runs = 0;
  int bootstrap_ok = 0;   // replicas that converged
  // The data's fit converged but fewer than half its bootstrap replicas did:
  // not located, and more seeds at its points are what it needs.
  bool unstable = false;
  std::vector<double> phi_used;
  FitData data;           // what was fitted (for the plots)
};

struct PhaseLines {
  double sigma = 0, mu = 0;
  LineFit j1, j2, j3;
  // phi_J2 from the fraction of packings that flow (flowing_fraction.hpp):
  // beside the eta fit, the finite box's window where flows cease.
  FlowingFraction j2_flowing;
  // phi_J3 from the cusp of the jammed packings' pressure (pressure_cusp.hpp):
  // beside the Delta L fit, what the structure says, as the SI's Fig. S7.
  PressureCusp j3_cusp;
  const LineFit& fit(Line l) const { return l == Line::J1 ? j1 : l == Line::J2 ? j2 : j3; }
};

// The error bar of a located line, (below, above) phi_c: phi_J1's
// asymmetric one where its profile gave it, else phi_c_err on both sides.
std::pair<double, double> error_bar(const LineFit& f);
// "0.5800 -0.0100 +0.0025" or "0.6425 +- 0.0003", as every message writes it.
std::string phi_text(const LineFit& f);

// How far the line lies beyond the nearest point it was fitted to (0 for
// the inflection): with no bound above it (phi_J2 where no phi above the
// flows was run that stops them), that distance is an extrapolation.
double beyond_data(const LineFit& f);
// "with alpha held at 1.75: phi_J1 0.6360, costing 14.38 in deviance against
// alpha free (p = 0.00015)", or why there is none.
std::string alpha_held_text(double alpha, const ProfiledLaw& held);

// A phi_J2 or phi_J3 power law with nothing above it that bounds it (no phi
// run where the flows stop, or where Delta L has vanished): an extrapolation.
bool extrapolated(const LineFit& f);

// The stress-cycle points the inflection of log Delta L needs (a cubic and
// its comparison with a straight line).
inline constexpr int kInflectionMinPoints = 5;

// All lines of the runs at one (sigma, mu).
PhaseLines fit_lines(const std::vector<RunRecord>& runs, const LineOptions& o = {});

// What a line is fitted to, from the point summaries.
FitData j1_data(const std::vector<PointSummary>& points);
FitData j2_data(const std::vector<PointSummary>& points);
// phi_J1's counts held at phi_c (count_profiled_law), the profile's scan
// reaching down to the lowest phi_J1 the data can locate, as its error's:
// the law new runs must rule out for the error to narrow to phi_c's side.
ProfiledLaw j1_profiled_law(const LineFit& j1, const std::vector<PointSummary>& points, double phi_c);
// A point whose creep runs do not place it in Flow or Flow & Jam (or that
// has none): a stress cycle there measures slip, not a flow.
bool holds_under_sigma(const PointSummary& p);
bool slip_point(const PointSummary& p);

// Whether Delta L has vanished at a slip_point: its mean over the seeds lies
// within slip_tolerance, or, above the lowest phi where it does above a
// slipping one (a vanished point below every slipping phi is one cycle's
// scatter, not the line), within one standard error of it (two runs or
// more). Above where Delta L vanished, a mean at the resolution is no
// evidence of slip, and counted as slip it would lift phi_J3's bound off the
// data (seen: the demo box at sigma 1e-3, 0.0103 +- 0.0060 D at 0.68 above
// 0.0018 D at 0.67, and phi_J3 not located).
class DeltaLVanishing {
 public:
  DeltaLVanishing(const std::vector<PointSummary>& points, double slip_tolerance);
  bool operator()(const PointSummary& p) const;
  // The lowest phi where the mean lies within the tolerance (1 where none does).
  double lowest() const { return lowest_; }

 private:
  double tol_, lowest_ = 1, above_slip_ = 1;
};
// Delta L at the points that hold under sigma and where it has not vanished
// (`vanished`: whether it has anywhere).
FitData j3_data(const std::vector<PointSummary>& points, const DeltaLVanishing& has_vanished, bool& vanished);

}  // namespace jamfarm
