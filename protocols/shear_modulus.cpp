#include "protocols/shear_modulus.hpp"

#include <chrono>
#include <cmath>
#include <numbers>

#include "protocols/creep.hpp"
#include "protocols/sampling.hpp"

namespace jamfarm {

namespace {
// The plate position averaged over a window (the residual elastic ringing
// averages out).
Vec2 mean_position(Engine& e, double duration, std::int64_t sps) {
  Vec2 sum = Vec2::Zero();
  const std::int64_t k = steps_in(duration, static_cast<double>(sps) * e.model().dt);
  for (std::int64_t s = 0; s < k; ++s) {
    e.run(sps);
    sum += e.plate_displacement();
  }
  return sum / static_cast<double>(k);
}
}  // namespace

RunOutcome run_shear_modulus(const Scene& packing, const ModulusSpec& spec, const EngineOptions& options,
                             const std::atomic<bool>* stop) {
  const auto wall0 = std::chrono::steady_clock::now();
  if (!(spec.d_sigma_fraction > 0 && spec.d_sigma_fraction < 1e-2))
    throw std::invalid_argument("shear modulus: d_sigma_fraction must be in (0, 1e-2)");
  if (spec.n_theta < 3) throw std::invalid_argument("shear modulus: n_theta must be >= 3");
  Engine e(packing, options);
  e.set_stop_flag(stop);
  CreepSpec creep = spec.creep;
  creep.unload_test = false;  // stay jammed under sigma
  RunOutcome out = run_creep(e, creep);
  out.protocol = "modulus";
  if (out.regime == Regime::flow || out.regime == Regime::runaway) {
    out.G = 0.0;  // a flowing packing has no static shear modulus
    out.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    return out;
  }
  const auto steps0 = e.step_count() - out.steps;
  const double t0 = e.time() - out.sim_time;
  const std::int64_t sps = steps_in(creep.sample_interval, e.model().dt);
  const double sigma = spec.creep.sigma, ds = spec.d_sigma_fraction * sigma, h = e.box().lz;
  // The first time the stress exceeds sigma the packing may settle a little
  // (a small irreversible step along the load): one sweep trains it, the
  // second is measured. Responses are taken from the centre of the measured
  // loop (the perturbation averages to zero over theta), after removing the
  // slow creep of the jammed packing: the loop is closed by measuring
  // theta = 0 again at its end, and that drift taken linear in time.
  std::vector<std::pair<double, Vec2>> raw;
  for (int sweep = 0; sweep < 2; ++sweep) {
    raw.clear();
    for (int k = 0; k <= spec.n_theta; ++k) {
      const double theta = 2 * std::numbers::pi * k / spec.n_theta;
      e.set_applied_stress({sigma + ds * std::cos(theta), ds * std::sin(theta)});
      e.run(steps_in(spec.settle_time, e.model().dt));
      const double t_mid = e.time() + 0.5 * spec.average_time;
      raw.push_back({t_mid, mean_position(e, spec.average_time, sps)});
    }
  }
  e.set_applied_stress({sigma, 0});
  const double t_first = raw.front().first, t_last = raw.back().first;
  const Vec2 drift = (raw.back().second - raw.front().second) / (t_last - t_first);
  raw.pop_back();
  std::vector<Vec2> r;
  Vec2 centre = Vec2::Zero();
  for (const auto& [t, p] : raw) {
    r.push_back(p - drift * (t - t_first));
    centre += r.back() / static_cast<double>(raw.size());
  }
  double sum = 0;
  for (int k = 0; k < spec.n_theta; ++k) {
    const Vec2 dr = r[k] - centre;
    out.theta.push_back(2 * std::numbers::pi * k / spec.n_theta);
    out.response.push_back({dr.x(), dr.y()});
    out.G_theta.push_back(ds / (dr.norm() / h));
    sum += dr.norm();
  }
  const double mean = sum / spec.n_theta;
  double var = 0;
  for (const auto& [dx, dy] : out.response) {
    const double xi = (std::hypot(dx, dy) - mean) / mean;
    out.xi.push_back(xi);
    var += xi * xi;
  }
  out.G = ds / (mean / h);
  // The spread over directions, as an error of the mean: G's anisotropy.
  out.G_err = *out.G * std::sqrt(var / (spec.n_theta * (spec.n_theta - 1.0)));
  out.steps = e.step_count() - steps0;
  out.sim_time = e.time() - t0;
  out.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return out;
}

}  // namespace jamfarm
