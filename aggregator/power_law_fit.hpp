#pragma once
// y = A |phi - phi_c|^p by weighted nonlinear least squares (Eigen's
// Levenberg-Marquardt), with phi_c, p and A all free, in log space:
//   log y_i = log A + p log|phi_i - phi_c| , weights y_i / err_i.
// phi_c is kept on its side of the data (below it for t_jam's divergence at
// phi_J1, above it for eta at phi_J2 and Delta L at phi_J3) by fitting
// log(gap), the distance from the nearest data point. A grid over the gap
// with linear fits gives the starting point. The gap may also be bounded
// (max_gap): where the definition of a line bounds it by the data (no steady
// flow is ever seen above phi_J2), a divergence the fit would put further
// away is held at the bound, and the result says so (at_bound).
// A mean waiting time measured by counting events (t_jam: flows that jammed)
// is fitted by the Poisson likelihood of its counts instead (FitData::counts).
#include <string>
#include <vector>

namespace jamfarm {

// What was seen at one phi while watching for an event: how many came in how
// much time (t_jam: the flows that jammed, in the flows' total time).
struct Count {
  double phi = 0;
  int events = 0;  // 0: none came, and the time watched still bounds the rate
  double exposure = 0;
};

struct FitData {
  std::vector<double> phi, y, err;  // y > 0, err > 0
  // Non-empty: y is a mean waiting time and the fit is to these counts, one
  // per phi watched, each by its Poisson deviance with exposure / y(phi)
  // expected (none expected where the law is not defined): a point of one
  // event is a count of one, not a value known to within its size, and the
  // long watches that saw none bound the divergence too. phi, y, err are then
  // the counts with an event (counted_data), for the start and the plots.
  std::vector<Count> counts;
};

// The fit data of counts: y = exposure / events and err = y / sqrt(events)
// at each phi with an event.
FitData counted_data(std::vector<Count> counts);

enum class CriticalSide {
  below_data,  // phi_c < every phi (t_jam ~ (phi - phi_J1)^-alpha)
  above_data,  // phi_c > every phi (eta ~ (phi_J2 - phi)^-gamma, Delta L ~ (phi_J3 - phi)^beta)
};

struct PowerLaw {
  bool ok = false;
  std::string reason;      // why not, when !ok
  double phi_c = 0, exponent = 0, amplitude = 0;
  double chi2_dof = 0;     // goodness of fit
  double deviance = 0;     // the weighted squares it minimised (of counts: their Poisson deviance)
  int points = 0;
  bool at_bound = false;   // phi_c held at edge + max_gap: the data alone put it further
  // Not ok because the fit ran off to phi_c 0.5 away or onto the nearest
  // point itself: the data show no divergence (rather than too few points).
  bool no_divergence = false;
};

// The points a fit of phi_c, exponent and amplitude needs.
inline constexpr int kPowerLawMinPoints = 4;

PowerLaw fit_power_law(const FitData& data, CriticalSide side, double max_gap = 0.5);
double evaluate(const PowerLaw& f, double phi);

// The interval of phi_c whose profile deviance (exponent and amplitude
// refitted at each phi_c) lies within `delta` of the least (1: 68%), for a
// fit of counts (FitData::counts) with phi_c below the data. A fit of few
// events pins phi_c on one side only: the jams near the lowest one bound it
// from above, while further below a steeper exponent fits about as well, and
// a bootstrap drawn from the fit does not see that side. The scan ends at
// `lowest` (lo is `lowest` when the deviance has not risen by delta there);
// the exponent is refitted within -12 .. 1 (alpha up to 12), so where the
// counts would take a steeper law still, that range bounds lo, not the data
// (the paper box's counts at round 10: 0.625 at alpha 12).
struct ProfileInterval {
  bool ok = false;
  double lo = 0, hi = 0;
};
ProfileInterval count_profile_interval(const FitData& data, double phi_c, double lowest, double delta = 1.0);

// The law of counts held at phi_c (below the data), its exponent and
// amplitude refitted as the profile does, and its deviance above the least
// over phi_c (the scan down to `lowest`, or to phi_c if that is lower): what
// new runs must rule out to narrow the profile. A watch of time T at phi
// where the law expects T / y(phi) events and none come adds 2 T / y(phi)
// to its deviance (the Poisson deviance of a count of none).
struct ProfiledLaw {
  bool ok = false;
  PowerLaw law;       // y = amplitude |phi - phi_c|^exponent (exponent < 0 for t_jam)
  double excess = 0;  // its deviance above the least
};
ProfiledLaw count_profiled_law(const FitData& data, double phi_c, double lowest);

// The law of counts with its exponent held (phi_c below the data, down to
// `lowest`, and the amplitude refitted): another work's exponent put to
// these counts (the paper's alpha 1.75). excess: its deviance above the
// least with the exponent free (the profile's scan, alpha up to 12: against
// a steeper free fit the excess is a lower bound), a likelihood ratio of one
// degree of freedom. Not ok without a jam.
ProfiledLaw count_law_at_exponent(const FitData& data, double exponent, double lowest);

// The profile's least itself: the law of counts of most likelihood with
// phi_c scanned down to `lowest` and the exponent within -12 .. 1, for when
// the free fit does not settle (its fit runs along a ridge toward the
// exponential t_jam, alpha growing as phi_c recedes: seen in the stress
// campaign at 5e-4 and 2e-3). law.deviance is that least; law.at_bound says
// it lies at the scan's reach (phi_c at `lowest`, or alpha at 12), where the
// counts would go further. Not ok without a jam.
ProfiledLaw count_profile_best(const FitData& data, double lowest);

}  // namespace jamfarm
