#pragma once
// Does t_jam diverge at all? phi_J1 is fitted as t_jam = A (phi - phi_J1)^-alpha
// to the Poisson counts of the flows that jammed (lines.cpp). A t_jam that
// only grows exponentially as phi falls, t_jam = exp(a - b phi), never
// diverges and has no phi_J1: a small box jams by fluctuation (SI Fig. S9),
// and its counts can be fitted by a power law whose phi_J1 means little.
// The power law tends to the exponential as phi_J1 -> -inf with
// alpha / (phi - phi_J1) held, so the exponential is the power law with one
// parameter less (at a limit point), and the deviance it loses against the
// power law's least says how strongly the counts ask for a divergence: a
// likelihood ratio, read as chi^2 of one degree of freedom (Wilks;
// approximate at a limit point). Reported beside phi_J1, located or not.
// Where the power law's free fit does not settle (it runs along a ridge
// toward that limit), the profile's least stands for it (alpha up to 12,
// phi_J1 down to the lowest that is a location): the test is then against
// the best power law within that reach.
#include <cmath>
#include <string>

#include "aggregator/power_law_fit.hpp"

namespace jamfarm {

struct JamRateDivergence {
  bool ok = false;
  std::string reason;                 // when not ok
  int points = 0, jams = 0;           // phi watched, flows that jammed
  PowerLaw law;                       // the power law of t_jam it is tested against (maximum likelihood)
  double power_law_deviance = 0;      // at the power law's maximum likelihood
  bool power_law_found_none = false;  // its fit ran off to no divergence (PowerLaw::no_divergence), or its
                                      // t_jam does not grow as phi falls (alpha <= 0): p = 1
  bool from_profile = false;          // its free fit did not settle: law is the profile's least
  double profile_lowest = 0;          // that profile's reach in phi_J1
  double efold = 0;                   // the exponential's: phi per e-fold of t_jam,
  double phi_ref = 0, t_jam_ref = 0;  // t_jam = t_jam_ref exp(-(phi - phi_ref) / efold)
  double exponential_t_jam(double phi) const { return t_jam_ref * std::exp(-(phi - phi_ref) / efold); }
  double exponential_deviance = 0;
  double deviance_lost = 0;           // exponential - power law (>= 0 up to the fits' reach)
  double p_no_divergence = 1;         // P(chi^2_1 > deviance_lost)
};

// From phi_J1's counts (j1_data: every phi watched, with its jams and flow
// time); `lowest`: the lowest phi_J1 that is a location (the profile's reach).
JamRateDivergence jam_rate_divergence(const FitData& j1_counts, double lowest);

// "divergence over an exponential t_jam (e-fold per 0.0010 in phi): deviance 2.14 lower, p = 0.14"
std::string to_text(const JamRateDivergence& d);

}  // namespace jamfarm
