#pragma once
// The "adaptive" section of a campaign spec: instead of a uniform grid in phi,
// locate the lines of the phase diagram to a stated precision, placing runs
// round by round where they reduce the error of the line they serve
// (scheduler/adaptive.hpp; the rules in docs/adaptive.md).
#include <array>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "aggregator/line.hpp"
#include "engine/json_reader.hpp"

namespace jamfarm {


// The lines wanted at one (sigma, mu), each with its precision (the target
// bootstrap error of phi_J).
struct AdaptiveTarget {
  double sigma = 0, mu = 0;
  std::array<bool, 3> wanted{true, true, true};      // by Line
  std::array<double, 3> precision{3e-3, 3e-3, 3e-3};  // by Line
  bool wants(Line l) const { return wanted[static_cast<int>(l)]; }
  double precision_of(Line l) const { return precision[static_cast<int>(l)]; }
};

struct AdaptiveBudget {
  double particle_steps = 0;  // 0: no limit
  double core_hours = 0;      // 0: no limit (wall time: not reproducible between machines)
  long tasks = 0;             // 0: no limit
};

struct AdaptiveSpec {
  double phi_min = 0, phi_max = 0;  // the range searched (calibrated phi)
  int initial_points = 6;           // the first round: evenly over the range
  int seeds_min = 4, seeds_max = 32;  // per new point; at most per point and protocol
  int round_tasks = 24;             // at most this many tasks per later round
  int max_rounds = 12;              // rounds after the first
  double t_max_limit = 0;           // tau: longest creep run a proposal may ask for (0: 8 x creep T_max)
  AdaptiveBudget budget;
  std::vector<AdaptiveTarget> targets;  // one per (sigma, mu) of the axes
  // Phi proposals are rounded to this grid (and identities stay exact).
  static constexpr double kPhiGrid = 1e-4;
};

// Reads the section (j at path "$.adaptive") for the (sigma, mu) points of
// the axes; `creep_t_max` fills the default t_max_limit. Throws InputError.
AdaptiveSpec read_adaptive(const JsonReader& r, const nlohmann::json& j, const std::vector<double>& sigma,
                           const std::vector<double>& mu, double creep_t_max);
nlohmann::json adaptive_json(const AdaptiveSpec& a);

// The first round's phi: initial_points evenly over [phi_min, phi_max], on the grid.
std::vector<double> initial_phi(const AdaptiveSpec& a);
double on_phi_grid(double phi);

}  // namespace jamfarm
