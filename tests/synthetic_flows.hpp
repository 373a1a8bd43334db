#pragma once
// Synthetic finished runs for the tests and benchmarks of the fits: creep
// runs watched for a jam (each flow jams after an exponential time of mean
// tau, or is still flowing when cut at T), and bare runs to fill in.
#include <cmath>
#include <string>
#include <vector>

#include "aggregator/runs.hpp"
#include "engine/random.hpp"

namespace jamfarm::testing {

// A finished run of a protocol at (phi, sigma, mu 0.1), of the given seed,
// its outcome for the caller to fill in.
inline RunRecord synthetic_run(const std::string& protocol, double phi, long seed, double sigma = 2e-3) {
  RunRecord r;
  r.protocol = protocol;
  r.phi = phi;
  r.sigma = sigma;
  r.mu = 0.1;
  r.seed = seed;
  if (protocol == "cycle") r.Z = 6.0;  // at rest jammed, as a cycle that measures Delta L is
  return r;
}

// One flow at (phi, sigma, mu 0.1), of the given seed: it jams after a
// Weibull time of scale tau and the given shape (1: the exponential).
inline RunRecord flow_watched_for_jam(double phi, long seed, double tau, double T, Random& rng, double sigma = 3e-3,
                                      double shape = 1.0) {
  RunRecord r = synthetic_run("creep", phi, seed, sigma);
  const double t = tau * std::pow(-std::log(1.0 - rng.uniform()), 1.0 / shape);
  if (t < T) {
    r.regime = "flow_then_jam";
    r.t_jam = t;
  } else {
    r.regime = "flow";
    r.censored = true;
    r.t_end = T;
  }
  return r;
}

// Flows of 8 seeds at phi_J1 + {-0.01, -0.005, 0, 0.005, 0.01, 0.015, 0.02,
// 0.03, 0.04} + shift, with t_jam = A (phi - phi_J1)^-alpha above phi_J1
// (none below), runs cut at T.
inline std::vector<RunRecord> flows_near_j1(Random& rng, double A, double T, double shift = 0, double sigma = 3e-3,
                                            double phi_J1 = 0.60, double alpha = 1.75) {
  std::vector<RunRecord> runs;
  for (double offset : {-0.01, -0.005, 0.0, 0.005, 0.01, 0.015, 0.02, 0.03, 0.04})
    for (long s = 1; s <= 8; ++s) {
      const double phi = phi_J1 + offset + shift;
      const double tau = phi > phi_J1 ? A * std::pow(phi - phi_J1, -alpha) : 1e300;
      runs.push_back(flow_watched_for_jam(phi, 100 + s, tau, T, rng, sigma));
    }
  return runs;
}

// Creep runs of `seeds` seeds at each phi that slip and jam under sigma, with
// the pressure of a cusp at phi_c: P = 0.008 - 0.05 (phi - phi_c) below it,
// 0.008 + 0.35 (phi - phi_c) above (the paper box's shape), each run's P
// off by a relative gaussian scatter of `scatter` (a sum of 12 uniforms).
inline std::vector<RunRecord> jammed_with_pressure_cusp(const std::vector<double>& phis, int seeds, double phi_c,
                                                        double scatter, Random& rng) {
  std::vector<RunRecord> runs;
  for (double phi : phis)
    for (long seed = 1; seed <= seeds; ++seed) {
      RunRecord r = synthetic_run("creep", phi, seed);
      r.regime = "slip_then_jam";
      r.t_jam = 5.0;
      r.Z = 6.0;
      double g = -6.0;
      for (int k = 0; k < 12; ++k) g += rng.uniform();
      r.P = (0.008 + (phi < phi_c ? -0.05 : 0.35) * (phi - phi_c)) * (1 + scatter * g);
      runs.push_back(r);
    }
  return runs;
}

}  // namespace jamfarm::testing
