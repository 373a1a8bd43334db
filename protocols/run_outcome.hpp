#pragma once
// What one run reports: the per-run outcome the phase diagram is made of.
// Every field is what `jamfarm run-one --json` prints and the catalog stores.
#include <optional>
#include <string>
#include <vector>

#include "engine/gap_profile.hpp"
#include "protocols/time_series.hpp"

namespace jamfarm {

// The observed behaviour of a creep run (shared/physics.md, "Run protocols").
enum class Regime {
  flow,           // steady flow up to the end of the run
  flow_then_jam,  // steady flow, then jammed at t_jam
  slip_then_jam,  // no steady flow: jammed after a slip (residual displacement on unloading)
  jam,            // elastic from the start: no residual displacement on unloading
  runaway,        // the plate decoupled from the packing and ran away
  none,           // not a creep run (stress cycle alone)
};
const char* to_string(Regime r);
Regime regime_from_string(const std::string& s);

// Time averages of the observables over a window of the run.
struct Averages {
  double t_begin = 0, t_end = 0;  // tau
  double Z = 0, P = 0, K_t = 0, K_r = 0, U_n = 0, U_t = 0, sliding = 0;
  int samples = 0;
};

struct RunOutcome {
  std::string protocol;   // creep, cycle, modulus
  Regime regime = Regime::none;
  std::string stop_reason;  // jammed, v_s converged, t_max, runaway, cycle done, ...
  double sigma = 0;       // kn/D
  double h = 0;           // gap, D (strain = displacement / h)
  // Steady flow (creep; absent when there was none).
  std::optional<double> v_s, v_s_err;  // D/tau
  std::optional<double> eta, eta_err;  // sigma / (v_s / h), kn tau / D (sigma in kn/D, v_s / h in 1/tau)
  std::optional<double> steady_from, steady_to;  // tau: the window v_s is measured on
  // Jamming.
  std::optional<double> t_jam;          // tau, absent when censored
  bool censored = false;                // did not jam by the end of the run
  double t_end = 0;                     // tau: when the run stopped (the censoring time)
  std::optional<double> displacement;   // plate travel before jamming (or to the end), D
  std::optional<double> residual;       // after unloading a jammed creep run, D
  // The contact number at rest after that unloading: below 3 the packing
  // unjammed when unloaded (jammed by the stress alone), and `residual` is
  // where the plate settled on a loose packing, not a solid's slip.
  std::optional<double> unloaded_Z;
  std::optional<double> runaway_time;   // tau
  // Stress cycle.
  std::optional<double> slip;           // Delta L: residual displacement of the cycle, D
  std::vector<std::pair<double, double>> cycle_curve;  // (sigma, x)
  // Shear modulus.
  std::optional<double> G;              // kn/D
  std::optional<double> G_err;
  std::vector<double> theta, xi, G_theta;  // the sweep: anisotropy xi(theta) and G(theta)
  std::vector<std::pair<double, double>> response;  // (dx, dy) of the plate per theta
  // State.
  Averages averages;       // over the final state: the steady window, or the jammed state
  std::optional<Averages> flowing;  // over the steady flow before jamming
  double q6 = 0;           // bond order at the end
  double q6_max = 0;       // largest over the run
  double solid_fraction = 0;      // solid-like grains at the end (ten Wolde-Frenkel)
  double solid_fraction_max = 0;  // largest over the run
  double layer_solid_max = 0;     // largest solid-like fraction of any 1 D layer, over the run
  std::vector<double> layer_solid;  // per layer at the end, bottom first
  bool ordered = false;    // q6_max or layer_solid_max above the spec's thresholds: crystallised
  std::optional<double> ordered_at;  // tau: the first check that found it ordered
  // The velocity and packing profile across the gap: averaged over the steady
  // window of a flow (over the flow before jamming), else at the end.
  GapProfile profile;
  std::vector<Sample> series;  // decimated
  long long steps = 0;
  double sim_time = 0;     // tau simulated (all phases)
  double wall_seconds = 0;
};

}  // namespace jamfarm
