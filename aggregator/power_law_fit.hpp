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
// A mean waiting time made of counted events (t_jam) is fitted by its
// Poisson likelihood instead, with the phi where none came (FitData).
#include <string>
#include <vector>

namespace jamfarm {

struct FitData {
  std::vector<double> phi, y, err;  // y > 0, err > 0
  // y a mean waiting time (t_jam): phi where no event came in the exposure
  // (flows that never jammed, their total flow time). Each adds the Poisson
  // deviance of seeing none, 2 exposure / y(phi), where the law is defined
  // (beyond phi_c on the data's side), so that the long flows that did not
  // jam bound the divergence too, not only the points that have a jam.
  std::vector<double> none_phi, none_exposure;
  // With y a mean waiting time from counted events: each point's count (then
  // y * count is its exposure, and its row is the Poisson deviance residual
  // of that count, not the log-space residual: a point of one jam is a count
  // of one, not a value known to within its size).
  std::vector<double> events;
};

enum class CriticalSide {
  below_data,  // phi_c < every phi (t_jam ~ (phi - phi_J1)^-alpha)
  above_data,  // phi_c > every phi (eta ~ (phi_J2 - phi)^-gamma, Delta L ~ (phi_J3 - phi)^beta)
};

struct PowerLaw {
  bool ok = false;
  std::string reason;      // why not, when !ok
  double phi_c = 0, exponent = 0, amplitude = 0;
  double chi2_dof = 0;     // goodness of fit
  int points = 0;
  bool at_bound = false;   // phi_c held at edge + max_gap: the data alone put it further
};

// The points a fit of phi_c, exponent and amplitude needs.
inline constexpr int kPowerLawMinPoints = 4;

PowerLaw fit_power_law(const FitData& data, CriticalSide side, double max_gap = 0.5);
double evaluate(const PowerLaw& f, double phi);

}  // namespace jamfarm
