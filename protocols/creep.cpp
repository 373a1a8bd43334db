#include "protocols/creep.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "protocols/block_average.hpp"
#include "protocols/bond_order.hpp"
#include "protocols/sampling.hpp"

namespace jamfarm {

namespace {

// Plate positions at every sample, decimated; entry k is at time k * spacing().
class Track {
 public:
  explicit Track(double dt_sample) : dt_(dt_sample) {}
  void push(double x) { x_.push(x); }
  double spacing() const { return dt_ * static_cast<double>(x_.stride()); }
  // The positions within [t0, t1].
  std::vector<double> window(double t0, double t1) const {
    const auto& x = x_.samples();
    const double s = spacing();
    const auto a = static_cast<std::size_t>(std::ceil(t0 / s - 1e-9));
    const auto b = std::min(x.size() - 1, static_cast<std::size_t>(std::floor(t1 / s + 1e-9)));
    if (a >= b) return {};
    return {x.begin() + static_cast<std::ptrdiff_t>(a), x.begin() + static_cast<std::ptrdiff_t>(b) + 1};
  }

 private:
  double dt_;
  Decimated<double> x_{1u << 17};
};

void set_steady_flow(RunOutcome& out, const Track& track, double t0, double t1) {
  const std::vector<double> x = track.window(t0, t1);
  if (x.size() < 3) return;
  const BlockAverage v = mean_velocity(x, track.spacing());
  out.steady_from = t0;
  out.steady_to = t1;
  out.v_s = v.mean;
  out.v_s_err = v.error;
  if (v.mean > 0) {
    out.eta = out.sigma / (v.mean / out.h);
    out.eta_err = *out.eta * v.error / v.mean;
  }
}

}  // namespace

RunOutcome run_creep(const Scene& packing, const CreepSpec& spec, const EngineOptions& options) {
  Engine e(packing, options);
  return run_creep(e, spec);
}

RunOutcome run_creep(Engine& e, const CreepSpec& spec) {
  const auto wall0 = std::chrono::steady_clock::now();
  RunOutcome out;
  out.protocol = "creep";
  out.sigma = spec.sigma;
  out.h = e.box().lz;
  const StopRules& stop = spec.stop;
  const double dt = e.model().dt;
  const std::int64_t sps = steps_in(spec.sample_interval, dt);
  const double ds = static_cast<double>(sps) * dt;
  const double t0 = e.time(), x0 = e.plate_displacement().x();
  const auto steps0 = e.step_count();
  const double n = static_cast<double>(e.grain_count());
  Decimated<Sample> series(static_cast<std::size_t>(spec.series_points));
  Track track(ds);
  auto sample = [&] {
    Sample s = take_sample(e);
    s.t -= t0;
    s.x -= x0;
    series.push(s);
    return s;
  };
  track.push(sample().x);
  auto sigma_at = [&](double t) {
    return spec.ramp_time > 0 && t < spec.ramp_time ? spec.sigma * t / spec.ramp_time : spec.sigma;
  };
  RestDetector rest(stop, n);
  double dwell_start = -1, dwell_x = 0, t = 0;
  double next_check = spec.ramp_time + stop.min_flow_time, next_order = spec.order_check_interval;
  bool jammed = false;
  for (std::int64_t k = 0;; ++k) {
    e.set_applied_stress({sigma_at((static_cast<double>(k) + 0.5) * ds), 0});
    try {
      e.run(sps);
    } catch (const EngineError& err) {
      if (err.kind != EngineError::Kind::plate_runaway) throw;
      out.regime = Regime::runaway;
      out.runaway_time = err.time - t0;
      out.stop_reason = "runaway";
      t = err.time - t0;
      break;
    }
    t = static_cast<double>(k + 1) * ds;
    const Sample s = sample();
    track.push(s.x);
    // Rest counts only once the full stress is on.
    if (rest.feed(t, s.x, s.K_t) && rest.since() >= spec.ramp_time - 1e-9) {
      dwell_start = rest.since();
      dwell_x = rest.x_since();
      jammed = true;
      out.stop_reason = "jammed";
      break;
    }
    if (t >= next_order - 1e-9) {
      out.q6_max = std::max(out.q6_max, bond_order_q6(e.scene()).q6);
      next_order += spec.order_check_interval;
    }
    if (t >= stop.t_max - 1e-9) {
      out.stop_reason = "t_max";
      break;
    }
    if (!stop.watch_for_jam && t >= next_check - 1e-9) {
      next_check += 1.0;  // once per tau
      const double from = spec.ramp_time + spec.transient_fraction * (t - spec.ramp_time);
      const BlockAverage v = mean_velocity(track.window(from, t), track.spacing());
      if (v.reliable && v.mean > 0 && v.error < stop.v_rel_error * v.mean) {
        out.stop_reason = "v_s converged";
        break;
      }
    }
  }
  out.t_end = t;
  out.profile = gap_profile(e, spec.profile_slabs);
  const double x_end = e.plate_displacement().x() - x0;
  if (out.regime != Regime::runaway) {
    if (jammed) {
      out.t_jam = dwell_start;
      out.displacement = dwell_x;
      out.averages = average(series.samples(), dwell_start, t);
      // Flowed steadily before jamming? Over the steady part of the time
      // before t_jam, the plate moved at a velocity well resolved above zero
      // (3 standard errors) and by at least flow_min_strain.
      const double flow_end = dwell_start;
      const double from = spec.ramp_time + spec.transient_fraction * (flow_end - spec.ramp_time);
      set_steady_flow(out, track, from, flow_end);
      const bool steady = out.v_s && *out.v_s > 3 * *out.v_s_err && out.steady_to &&
                          *out.v_s * (*out.steady_to - *out.steady_from) / out.h >= spec.flow_min_strain;
      if (steady) {
        out.regime = Regime::flow_then_jam;
        out.flowing = average(series.samples(), from, flow_end);
      } else {
        out.v_s = out.v_s_err = out.eta = out.eta_err = out.steady_from = out.steady_to = std::nullopt;
        out.regime = dwell_x > spec.slip_tolerance ? Regime::slip_then_jam : Regime::jam;
      }
    } else {
      out.regime = Regime::flow;
      out.censored = true;
      out.displacement = x_end;
      const double from = spec.ramp_time + spec.transient_fraction * (t - spec.ramp_time);
      set_steady_flow(out, track, from, t);
      out.averages = average(series.samples(), from, t);
    }
  } else {
    out.displacement = x_end;
    out.censored = true;
    out.averages = average(series.samples(), 0, t);
  }
  out.q6 = bond_order_q6(e.scene()).q6;
  out.q6_max = std::max(out.q6_max, out.q6);
  out.ordered = out.q6_max > spec.order_threshold;

  // Slip or elastic? Unload a packing that jammed without flowing and see
  // whether the plate comes back.
  if (jammed && out.regime != Regime::flow_then_jam && spec.unload_test) {
    const auto ku = steps_in(spec.unload_time, ds);
    for (std::int64_t k = 0; k < ku; ++k) {
      e.set_applied_stress({spec.sigma * (1.0 - (static_cast<double>(k) + 0.5) / static_cast<double>(ku)), 0});
      e.run(sps);
      sample();
    }
    e.set_applied_stress({0, 0});
    RestDetector unloaded(stop, n);
    for (double tr = 0; tr < stop.t_max; tr += ds) {
      e.run(sps);
      const Sample s = sample();
      if (unloaded.feed(tr, s.x, s.K_t)) break;
    }
    out.residual = e.plate_displacement().x() - x0;
    out.regime = std::abs(*out.residual) > spec.slip_tolerance ? Regime::slip_then_jam : Regime::jam;
  }
  out.series = series.samples();
  out.steps = e.step_count() - steps0;
  out.sim_time = e.time() - t0;
  out.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return out;
}

}  // namespace jamfarm
