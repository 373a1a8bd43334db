#include "protocols/stress_cycle.hpp"

#include <chrono>
#include <cmath>

#include "protocols/sampling.hpp"

namespace jamfarm {

RunOutcome run_stress_cycle(const Scene& packing, const CycleSpec& spec, const EngineOptions& options,
                            const std::atomic<bool>* stop) {
  const auto wall0 = std::chrono::steady_clock::now();
  if (!(spec.rate > 0)) throw std::invalid_argument("stress cycle: rate must be > 0");
  Engine e(packing, options);
  e.set_stop_flag(stop);
  RunOutcome out;
  out.protocol = "cycle";
  out.sigma = spec.sigma;
  out.h = e.box().lz;
  const double dt = e.model().dt;
  const std::int64_t sps = steps_in(spec.sample_interval, dt);
  const double ds = static_cast<double>(sps) * dt;
  const double t0 = e.time(), x0 = e.plate_displacement().x();
  const auto steps0 = e.step_count();
  const double n = static_cast<double>(e.grain_count());
  Decimated<Sample> series(2000);
  Decimated<std::pair<double, double>> curve(static_cast<std::size_t>(spec.curve_points));
  auto sample = [&] {
    Sample s = take_sample(e);
    s.t -= t0;
    s.x -= x0;
    series.push(s);
    curve.push({s.sigma, s.x});
    return s;
  };
  sample();
  const double t_up = spec.sigma / spec.rate;
  const std::int64_t ramp = steps_in(t_up, ds);
  // Up, then down: sigma(t) piecewise constant over each sample interval.
  for (std::int64_t k = 0; k < 2 * ramp; ++k) {
    const double u = (static_cast<double>(k % ramp) + 0.5) / static_cast<double>(ramp);
    e.set_applied_stress({spec.sigma * (k < ramp ? u : 1.0 - u), 0});
    e.run(sps);
    sample();
  }
  e.set_applied_stress({0, 0});
  // At rest at sigma = 0: the plate has stopped and the grains too.
  RestDetector rest(spec.stop, n);
  out.stop_reason = "relax_max";
  for (double tr = 0; tr < spec.relax_max; tr += ds) {
    e.run(sps);
    const Sample s = sample();
    if (rest.feed(tr, s.x, s.K_t)) {
      out.stop_reason = "cycle done";
      break;
    }
  }
  out.slip = e.plate_displacement().x() - x0;
  out.displacement = out.slip;
  out.t_end = e.time() - t0;
  out.averages = average(series.samples(), out.t_end - spec.stop.jam_dwell, out.t_end);
  out.cycle_curve = curve.samples();
  out.series = series.samples();
  out.profile = gap_profile(e, 16);
  out.steps = e.step_count() - steps0;
  out.sim_time = out.t_end;
  out.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return out;
}

}  // namespace jamfarm
