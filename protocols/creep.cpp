#include "protocols/creep.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "engine/binary_io.hpp"
#include "protocols/block_average.hpp"
#include "protocols/bond_order.hpp"
#include "protocols/sampling.hpp"

namespace jamfarm {

namespace {

// Run times are sums of sample intervals: a time reached within this (tau)
// counts as reached, whatever the round-off of the sum.
constexpr double kTimeTolerance = 1e-9;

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
    const auto a = static_cast<std::size_t>(std::ceil(std::max(0.0, t0) / s - kTimeTolerance));
    const auto b = std::min(x.size() - 1, static_cast<std::size_t>(std::floor(t1 / s + kTimeTolerance)));
    if (a >= b) return {};
    return {x.begin() + static_cast<std::ptrdiff_t>(a), x.begin() + static_cast<std::ptrdiff_t>(b) + 1};
  }
  Decimated<double>& data() { return x_; }
  const Decimated<double>& data() const { return x_; }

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

// A flow's v_s is known when its block-averaged error is below v_rel_error
// and the flow is stationary: the two halves of the window agree within
// three joint errors. (The error alone is not enough: at low stress a flow
// can keep accelerating for tens of tau while each stretch of it looks
// precise; bench/stopping_rules.cpp found a run stopped 26% low that way.)
bool velocity_known(const std::vector<double>& x, double spacing, double v_rel_error) {
  const BlockAverage v = mean_velocity(x, spacing);
  if (!v.reliable || v.mean <= 0 || v.error >= v_rel_error * v.mean) return false;
  const auto mid = x.begin() + static_cast<std::ptrdiff_t>(x.size() / 2);
  const BlockAverage a = mean_velocity(std::vector<double>(x.begin(), mid + 1), spacing);
  const BlockAverage b = mean_velocity(std::vector<double>(mid, x.end()), spacing);
  return a.reliable && b.reliable && std::abs(a.mean - b.mean) <= 3 * std::hypot(a.error, b.error);
}

enum class Stop : int { running, jammed, converged, t_max, runaway };
const char* stop_text(Stop s) {
  switch (s) {
    case Stop::running: return "running";
    case Stop::jammed: return "jammed";
    case Stop::converged: return "v_s converged";
    case Stop::t_max: return "t_max";
    case Stop::runaway: return "runaway";
  }
  return "?";
}

// Layers of about 1 D across the gap for the local order measure.
int order_layers(double lz) { return std::max(1, static_cast<int>(std::lround(lz))); }

}  // namespace

struct CreepRun::State {
  State(const CreepSpec& spec, double sample_dt, double grain_count, double lz)
      : series(static_cast<std::size_t>(spec.series_points)),
        track(sample_dt),
        rest(spec.stop, grain_count),
        profiles(spec.profile_slabs, lz, 1.0) {}
  Decimated<Sample> series;
  Track track;
  RestDetector rest;
  ProfileAverage profiles;  // in blocks of 1 tau
  double solid_max = 0, layer_solid_max = 0, ordered_at = -1;
  double t0 = 0, x0 = 0, ds = 0, grains = 0;
  std::int64_t steps0 = 0, sps = 0, k = 0;
  double t = 0, next_check = 0, next_order = 0, dwell_start = -1, dwell_x = 0;
  double q6_max = 0, runaway_time = 0, wall = 0;
  Stop stop = Stop::running;
  std::chrono::steady_clock::time_point wall_mark = std::chrono::steady_clock::now();
};

CreepRun::CreepRun(Engine& e, const CreepSpec& spec) : e_(e), spec_(spec) {
  const double dt = e.model().dt;
  const std::int64_t sps = steps_in(spec.sample_interval, dt);
  const double ds = static_cast<double>(sps) * dt;
  s_ = std::make_unique<State>(spec, ds, static_cast<double>(e.grain_count()), e.box().lz);
  s_->sps = sps;
  s_->ds = ds;
  s_->grains = static_cast<double>(e.grain_count());
  s_->t0 = e.time();
  s_->x0 = e.plate_displacement().x();
  s_->steps0 = e.step_count();
  s_->next_check = spec.ramp_time + spec.stop.min_flow_time;
  s_->next_order = spec.order_check_interval;
  Sample first = take_sample(e);
  first.t = 0;
  first.x = 0;
  s_->series.push(first);
  s_->track.push(0);
}

CreepRun::~CreepRun() = default;

double CreepRun::time() const { return s_->t; }

LocalOrder CreepRun::check_order(const Scene* now) {
  State& s = *s_;
  const Scene scene = now ? *now : e_.scene();
  const double q6 = bond_order_q6(scene).q6;
  const LocalOrder local = local_order(scene, order_layers(scene.box.lz));
  s.q6_max = std::max(s.q6_max, q6);
  s.solid_max = std::max(s.solid_max, local.solid_fraction);
  s.layer_solid_max = std::max(s.layer_solid_max, local.max_layer_solid);
  if (s.ordered_at < 0 && (q6 > spec_.order_threshold || local.max_layer_solid > spec_.solid_threshold))
    s.ordered_at = s.t;
  return local;
}

bool CreepRun::advance(std::int64_t samples) {
  State& s = *s_;
  const StopRules& stop = spec_.stop;
  auto sigma_at = [&](double t) {
    return spec_.ramp_time > 0 && t < spec_.ramp_time ? spec_.sigma * t / spec_.ramp_time : spec_.sigma;
  };
  for (std::int64_t n = 0; n < samples && s.stop == Stop::running; ++n) {
    e_.set_applied_stress({sigma_at((static_cast<double>(s.k) + 0.5) * s.ds), 0});
    try {
      e_.run(s.sps);
    } catch (const EngineError& err) {
      if (err.kind != EngineError::Kind::plate_runaway) throw;
      s.runaway_time = err.time - s.t0;
      s.t = s.runaway_time;
      s.stop = Stop::runaway;
      break;
    }
    ++s.k;
    s.t = static_cast<double>(s.k) * s.ds;
    Sample smp = take_sample(e_);
    smp.t -= s.t0;
    smp.x -= s.x0;
    s.series.push(smp);
    s.track.push(smp.x);
    s.profiles.add(s.t - 0.5 * s.ds, gap_profile(e_, spec_.profile_slabs));
    // Rest counts only once the full stress is on.
    // (Run to t_max: a jam the plate left again is forgotten; a later one counts.)
    if (stop.run_to_t_max && s.dwell_start >= 0 && std::abs(smp.x - s.dwell_x) > spec_.slip_tolerance)
      s.dwell_start = -1;
    if (s.rest.feed(s.t, smp.x, smp.K_t) && s.rest.since() >= spec_.ramp_time - kTimeTolerance && s.dwell_start < 0) {
      s.dwell_start = s.rest.since();
      s.dwell_x = s.rest.x_since();
      if (!stop.run_to_t_max) {
        s.stop = Stop::jammed;
        break;
      }
    }
    if (s.t >= s.next_order - kTimeTolerance) {
      check_order();
      s.next_order += spec_.order_check_interval;
    }
    if (s.t >= stop.t_max - kTimeTolerance) {
      s.stop = Stop::t_max;
      break;
    }
    if (!stop.watch_for_jam && !stop.run_to_t_max && s.t >= s.next_check - kTimeTolerance) {
      s.next_check += 1.0;  // once per tau
      const double from = spec_.ramp_time + spec_.transient_fraction * (s.t - spec_.ramp_time);
      if (velocity_known(s.track.window(from, s.t), s.track.spacing(), stop.v_rel_error)) {
        s.stop = Stop::converged;
        break;
      }
    }
  }
  return s.stop != Stop::running;
}

RunOutcome CreepRun::finish() {
  State& s = *s_;
  RunOutcome out;
  out.protocol = "creep";
  out.sigma = spec_.sigma;
  out.h = e_.box().lz;
  out.stop_reason = stop_text(s.stop);
  out.t_end = s.t;
  out.profile = gap_profile(e_, spec_.profile_slabs);
  const bool jammed = classify(out);
  record_order(out);
  // Slip or elastic? Unload a packing that jammed without flowing and see
  // whether the plate comes back.
  if (jammed && out.regime != Regime::flow_then_jam && spec_.unload_test) unload(out);
  out.series = s.series.samples();
  out.steps = e_.step_count() - s.steps0;
  out.sim_time = e_.time() - s.t0;
  const auto now = std::chrono::steady_clock::now();
  out.wall_seconds = s.wall + std::chrono::duration<double>(now - s.wall_mark).count();
  return out;
}

bool CreepRun::classify(RunOutcome& out) {
  State& s = *s_;
  const double x_end = e_.plate_displacement().x() - s.x0;
  // Run to t_max: a jam seen on the way counts if the plate stayed where it stopped.
  const bool stayed_jammed = spec_.stop.run_to_t_max && s.stop == Stop::t_max && s.dwell_start >= 0 &&
                             std::abs(x_end - s.dwell_x) <= spec_.slip_tolerance;
  const bool jammed = s.stop == Stop::jammed || stayed_jammed;
  if (s.stop == Stop::runaway) {
    out.regime = Regime::runaway;
    out.runaway_time = s.runaway_time;
    out.displacement = x_end;
    out.censored = true;
    out.averages = average(s.series.samples(), 0, s.t);
  } else if (jammed) {
    out.t_jam = s.dwell_start;
    out.displacement = s.dwell_x;
    out.averages = average(s.series.samples(), s.dwell_start, s.t);
    // Flowed steadily before jamming? Over the steady part of the time
    // before t_jam, the plate moved at a velocity well resolved above zero
    // (3 standard errors) and by at least flow_min_strain.
    const double flow_end = s.dwell_start;
    const double from = spec_.ramp_time + spec_.transient_fraction * (flow_end - spec_.ramp_time);
    set_steady_flow(out, s.track, from, flow_end);
    const bool steady = out.v_s && *out.v_s > 3 * *out.v_s_err && out.steady_to &&
                        *out.v_s * (*out.steady_to - *out.steady_from) / out.h >= spec_.flow_min_strain;
    if (steady) {
      out.regime = Regime::flow_then_jam;
      out.flowing = average(s.series.samples(), from, flow_end);
    } else {
      out.v_s = out.v_s_err = out.eta = out.eta_err = out.steady_from = out.steady_to = std::nullopt;
      out.regime = s.dwell_x > spec_.slip_tolerance ? Regime::slip_then_jam : Regime::jam;
    }
  } else {
    out.regime = Regime::flow;
    out.censored = true;
    out.displacement = x_end;
    const double from = spec_.ramp_time + spec_.transient_fraction * (s.t - spec_.ramp_time);
    set_steady_flow(out, s.track, from, s.t);
    out.averages = average(s.series.samples(), from, s.t);
  }
  return jammed;
}

void CreepRun::record_order(RunOutcome& out) {
  State& s = *s_;
  const Scene end = e_.scene();
  const LocalOrder local = check_order(&end);
  out.q6 = bond_order_q6(end).q6;
  out.q6_max = s.q6_max;
  out.solid_fraction = local.solid_fraction;
  out.layer_solid = local.layer_solid;
  out.solid_fraction_max = s.solid_max;
  out.layer_solid_max = s.layer_solid_max;
  out.ordered = s.ordered_at >= 0;
  if (out.ordered) out.ordered_at = s.ordered_at;
  // The profile of the flow: averaged over the steady window, if there was one.
  if (out.steady_from && out.steady_to) {
    GapProfile mean = s.profiles.mean(*out.steady_from, *out.steady_to);
    if (!mean.z.empty()) out.profile = std::move(mean);
  }
}

void CreepRun::unload(RunOutcome& out) {
  State& s = *s_;
  auto sample = [&] {
    Sample smp = take_sample(e_);
    smp.t -= s.t0;
    smp.x -= s.x0;
    s.series.push(smp);
    return smp;
  };
  const auto ku = steps_in(spec_.unload_time, s.ds);
  for (std::int64_t k = 0; k < ku; ++k) {
    e_.set_applied_stress({spec_.sigma * (1.0 - (static_cast<double>(k) + 0.5) / static_cast<double>(ku)), 0});
    e_.run(s.sps);
    sample();
  }
  e_.set_applied_stress({0, 0});
  RestDetector unloaded(spec_.stop, s.grains);
  for (double tr = 0; tr < spec_.stop.t_max; tr += s.ds) {
    e_.run(s.sps);
    const Sample smp = sample();
    if (unloaded.feed(tr, smp.x, smp.K_t)) break;
  }
  out.residual = e_.plate_displacement().x() - s.x0;
  out.unloaded_Z = take_sample(e_).Z;
  out.regime = std::abs(*out.residual) > spec_.slip_tolerance ? Regime::slip_then_jam : Regime::jam;
}

namespace {
// A part of the state that saves and loads itself.
template <class T>
void part(BinaryWriter& w, const T& x) {
  x.save(w);
}
template <class T>
void part(BinaryReader& r, T& x) {
  x.load(r);
}

// The state, one list for both directions (io: BinaryWriter or
// BinaryReader), in the order of the checkpoint format.
template <class IO, class S>
void state_fields(IO& io, S& s) {
  part(io, s.series);
  part(io, s.track.data());
  part(io, s.rest);
  part(io, s.profiles);
  for (auto* v : {&s.t0, &s.x0, &s.ds, &s.grains, &s.t, &s.next_check, &s.next_order, &s.dwell_start, &s.dwell_x,
                  &s.q6_max, &s.runaway_time, &s.solid_max, &s.layer_solid_max, &s.ordered_at})
    io.pod(*v);
  io.pod(s.steps0);
  io.pod(s.sps);
  io.pod(s.k);
  io.pod(s.stop);  // an int underneath, as the format has it
}
}  // namespace

void CreepRun::save(std::ostream& os) const {
  const State& s = *s_;
  BinaryWriter w(os);
  state_fields(w, s);
  w.pod(s.wall + std::chrono::duration<double>(std::chrono::steady_clock::now() - s.wall_mark).count());
}

void CreepRun::load(std::istream& is) {
  State& s = *s_;
  BinaryReader r(is);
  state_fields(r, s);
  r.pod(s.wall);
  s.wall_mark = std::chrono::steady_clock::now();
}

RunOutcome run_creep(const Scene& packing, const CreepSpec& spec, const EngineOptions& options) {
  Engine e(packing, options);
  return run_creep(e, spec);
}

RunOutcome run_creep(Engine& e, const CreepSpec& spec) {
  CreepRun run(e, spec);
  while (!run.advance(1 << 20)) {
  }
  return run.finish();
}

}  // namespace jamfarm
