#pragma once
// phi_J3 from the structure of the jammed packings: the cusp of their
// pressure. The SI (Finite size effects at phi_J3, Fig. S7) locates phi_J3,
// where the slip vanishes, by the cusp of the pressure against phi, where
// the structural quantities of the jammed states stop being set by the
// shear stress alone: below it P under sigma stays on a plateau (or falls
// slowly), above it the packing is compressed and, with linear springs, P
// rises linearly with phi. Where Delta L falls exponentially and never
// vanishes within what packs (the paper's box, docs/paper-comparison.md),
// this is the estimate of phi_J3 the data still give.
//
// A broken line is fitted to the points' mean P of the creep runs that
// jammed (weights: the seeds' pooled spread, as every fit): P = P_c +
// s_below (phi - phi_c) below phi_c, P_c + s_above (phi - phi_c) above, phi_c
// scanned over the breaks where P turns up (s_above > 0 and steeper than
// abs(s_below): the plateau's P is the shear stress's, the rise the
// packing's compression). It is a cusp only where that broken line
// describes the data significantly better than one straight line (F test,
// 95%).
#include <string>
#include <vector>

#include "aggregator/power_law_fit.hpp"
#include "aggregator/points.hpp"

namespace jamfarm {

struct PressureCusp {
  bool ok = false;
  std::string reason;               // when not ok
  // The error: the larger of the bootstrap's spread over seeds (set by
  // fit_lines) and profile_err.
  double phi_c = 0, phi_c_err = 0;
  // Half the 68% interval of chi2's profile over phi_c (scaled by chi2/dof
  // where that exceeds 1): with a handful of seeds a point's own spread, and
  // so the bootstrap's, is an estimate that varies by half (pooled_spread.hpp).
  double profile_err = 0;
  double P_c = 0;                   // the pressure there (kn/D)
  double slope_below = 0, slope_above = 0;  // dP/dphi (kn/D)
  double F = 0;                     // the broken line's improvement on a straight one
  // The break found, but with fewer than kPressureCuspPointsAbove phi above
  // it (the rise is not shown to be a line): not located, and where runs
  // above it would settle it (the adaptive rounds place them).
  bool few_above = false;
  // The break found in the data, but seen by fewer than half the bootstrap's
  // replicas (fit_lines): the phi at the break scatter over their few seeds,
  // and more seeds there settle it (the adaptive rounds place them).
  bool unstable = false;
  int points = 0, points_above = 0, runs = 0;
  int bootstrap_ok = 0;
  FitData data;                     // phi, mean P, its error (for the plots)
};

// The phi the cusp needs: two slopes and where they meet, with a point to
// spare for the F test; and above the break, three phi, so that the rise
// is a line seen, not one drawn through two points.
inline constexpr int kPressureCuspMinPoints = 5;
inline constexpr int kPressureCuspPointsAbove = 3;
// How far above the break a phi must lie to be on the rise: the phi grid.
inline constexpr double kPressureCuspBreakWidth = 1e-4;

// Whether phi lies on the rise above a break at phi_c; a phi within the phi
// grid of the break sits on it (seen: 8 x 8 x 8 at 5e-4, the break put 1e-5
// below 0.6559, a point of the plateau, with two phi on the rise beyond it).
inline bool on_the_rise(double phi, double phi_c) { return phi > phi_c + kPressureCuspBreakWidth; }

PressureCusp pressure_cusp(const std::vector<PointSummary>& points);

// "0.6625 +- 0.0021 (dP/dphi -0.05 below, 0.37 above; F = 31 over a straight line, 13 phi)"
std::string to_text(const PressureCusp& c);

}  // namespace jamfarm
