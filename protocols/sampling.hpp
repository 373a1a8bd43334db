#pragma once
// Shared by the protocols: one sample of the observables, and time averages
// of a window of samples.
#include <cmath>
#include <deque>

#include "engine/engine.hpp"
#include "protocols/protocol_spec.hpp"
#include "protocols/run_outcome.hpp"

namespace jamfarm {

inline Sample take_sample(const Engine& e) {
  const Observables o = e.observables();
  return {o.time, e.applied_stress().x(), o.plate_displacement.x(), o.plate_velocity.x(),
          o.kinetic_translational, o.kinetic_rotational, o.elastic_normal, o.elastic_tangential,
          o.contact_number, o.pressure, o.sliding_fraction};
}

inline Averages average(const std::vector<Sample>& s, double t_begin, double t_end) {
  Averages a;
  a.t_begin = t_begin;
  a.t_end = t_end;
  for (const Sample& x : s) {
    if (x.t < t_begin || x.t > t_end) continue;
    a.Z += x.Z;
    a.P += x.P;
    a.K_t += x.K_t;
    a.K_r += x.K_r;
    a.U_n += x.U_n;
    a.U_t += x.U_t;
    a.sliding += x.sliding;
    ++a.samples;
  }
  if (a.samples) {
    const double n = a.samples;
    a.Z /= n; a.P /= n; a.K_t /= n; a.K_r /= n; a.U_n /= n; a.U_t /= n; a.sliding /= n;
  }
  return a;
}

// Watches samples for rest (StopRules): the plate's mean velocity over the
// last `dwell` below v_max, and K_t per grain below k_max all along.
class RestDetector {
 public:
  RestDetector(const StopRules& r, double grains) : rules_(r), grains_(grains) {}
  // Feed one sample; true once the last dwell was at rest.
  bool feed(double t, double x, double kinetic) {
    if (kinetic / grains_ >= rules_.jam_kinetic) {
      window_.clear();
      hot_ = t;
    }
    window_.push_back({t, x});
    while (window_.size() > 1 && window_[1].first <= t - rules_.jam_dwell + 1e-9) window_.pop_front();
    const auto& [t0, x0] = window_.front();
    return t - t0 >= rules_.jam_dwell - 1e-9 && t0 >= hot_ && std::abs(x - x0) < rules_.jam_velocity * (t - t0);
  }
  // The start of the resting window and the plate position then.
  double since() const { return window_.front().first; }
  double x_since() const { return window_.front().second; }

  template <class Writer>
  void save(Writer& w) const {
    w.pod(hot_);
    w.vec(std::vector<std::pair<double, double>>(window_.begin(), window_.end()));
  }
  template <class Reader>
  void load(Reader& r) {
    r.pod(hot_);
    std::vector<std::pair<double, double>> v;
    r.vec(v);
    window_.assign(v.begin(), v.end());
  }

 private:
  StopRules rules_;
  double grains_;
  double hot_ = -1e300;
  std::deque<std::pair<double, double>> window_;
};

// Steps of length dt in a duration, at least one.
inline std::int64_t steps_in(double duration, double dt) {
  const auto n = static_cast<std::int64_t>(std::llround(duration / dt));
  return n < 1 ? 1 : n;
}

}  // namespace jamfarm
