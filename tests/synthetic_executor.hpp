#pragma once
// A stand-in for the engine with known lines (phi_J1, phi_J2, phi_J3 and
// their exponents): each run's outcome is drawn from the laws of the paper
// with noise, seeded by the run's identity, so a farm with it is as
// deterministic as the real one and takes microseconds per run.
#include <cmath>
#include <cstdint>
#include <nlohmann/json.hpp>

#include "engine/random.hpp"
#include "scheduler/campaign_spec.hpp"
#include "scheduler/task_runner.hpp"
#include "scheduler/tasks.hpp"

namespace jamfarm::testing {

struct SyntheticLines {
  double j1 = 0.600, j2 = 0.620, j3 = 0.640;
  double alpha = 1.75, gamma = 0.75, beta = 1.6;
  double t_jam_at_1 = 0.0158;  // A: mean t_jam = A (phi - phi_J1)^-alpha, tau (50 tau at 0.01 above)
  double eta_amplitude = 1e-4;  // B: eta = B (phi_J2 - phi)^-gamma
  double slip_amplitude = 1e3;  // C: Delta L = C (phi_J3 - phi)^beta, D
  double noise = 0.03;          // relative scatter of eta, Delta L and G between seeds
  double modulus = 2e-3;        // G of the jammed packings, kn/D
  double unpackable_from = 1.0; // packings at this phi and above cannot be prepared
  // This fraction of the packings, at any phi, still move after their
  // relaxation (as one near the frictionless jamming point can): that seed's
  // packing fails, the phi packs.
  double restless_fraction = 0.0;
  // Below phi_J2, this fraction of the prepared packings hold: the run slips
  // and jams within ~1 tau without flowing (the preparation, not a flow jamming).
  double held_fraction = 0.0;
  // > 0: Delta L = 2 exp(-(phi - phi_J2) / slip_decay) D at every phi above
  // phi_J2, never vanishing nor crossing over (plastic throughout, as the
  // paper box's at sigma 2e-3; set phi_J3 above the range with it).
  double slip_decay = 0.0;
  // Another realization of the same laws: 0 draws each run's outcome from
  // its identity alone; any other value mixes it in (a benchmark judged on
  // one draw of the noise is judged on that draw).
  std::uint64_t universe = 0;
};

class SyntheticExecutor : public TaskExecutor {
 public:
  explicit SyntheticExecutor(SyntheticLines lines = {}) : l_(lines) {}

  PackingResult prepare(const nlohmann::json& params, const EngineOptions&, const std::atomic<bool>*) override {
    if (params.at("phi").get<double>() >= l_.unpackable_from)
      throw std::invalid_argument("preparation: the grains do not fit (synthetic)");
    if (l_.restless_fraction > 0 && Random(content_hash64(params.dump())).uniform() < l_.restless_fraction)
      throw std::invalid_argument("preparation: the packing of 100 grains still moves after 60 tau (synthetic)");
    return {"{}", {{"grains", 100}, {"phi", 0.0}, {"phi_nominal", 0.0}, {"pressure", 0.0}, {"Z", 0.0}, {"steps", 0}}};
  }

  TaskResult run(const TaskInput& in, const CheckpointSink&, const std::atomic<bool>*) override {
    const TaskRecord& t = in.task;
    const CampaignSpec s = parse_campaign(nlohmann::json::parse(t.params), "task", SpecOrigin::stored);
    Random rng(l_.universe ? mix_seed(content_hash64(t.hash), l_.universe) : content_hash64(t.hash));
    auto gauss = [&] {
      double g = 0;
      for (int k = 0; k < 12; ++k) g += rng.uniform();
      return g - 6.0;
    };
    const double phi = t.phi, h = s.geometry.lz, dt = s.model.dt;
    nlohmann::json o{{"protocol", t.protocol}, {"sigma", t.sigma}, {"ordered", false}, {"censored", false}};
    if (t.protocol == "cycle") {
      const double slip = l_.slip_decay > 0 ? 2.0 * std::exp(-(phi - l_.j2) / l_.slip_decay) * (1 + l_.noise * gauss())
                          : phi < l_.j3 ? l_.slip_amplitude * std::pow(l_.j3 - phi, l_.beta) * (1 + l_.noise * gauss())
                                        : 0.002 * rng.uniform();
      o["regime"] = "none";
      o["slip"] = phi < l_.j2 ? 50.0 : slip;  // a cycle through a flow travels far
      o["Z"] = 6.0;                           // at rest, jammed
      o["steps"] = 1000;
      return {false, o, nlohmann::json::object()};
    }
    if (t.protocol == "modulus") {  // G where the packing jams, none where it flows
      const bool jams = phi >= l_.j2;
      o["regime"] = jams ? (phi < l_.j3 ? "slip_then_jam" : "jam") : "flow";
      o["G"] = jams ? l_.modulus * (1 + l_.noise * gauss()) : 0.0;
      o["steps"] = 2000;
      return {false, o, nlohmann::json::object()};
    }
    const double t_max = s.protocol_specs.creep.stop.t_max;
    // (drawn only when asked for, so that every other outcome stays as it was)
    const bool held = l_.held_fraction > 0 && phi < l_.j2 && rng.uniform() < l_.held_fraction;
    if (phi < l_.j2 && !held) {
      const double eta = l_.eta_amplitude * std::pow(l_.j2 - phi, -l_.gamma) * (1 + l_.noise * gauss());
      double t_jam = 1e300;
      if (phi > l_.j1) t_jam = -l_.t_jam_at_1 * std::pow(phi - l_.j1, -l_.alpha) * std::log(1 - rng.uniform());
      o["eta"] = eta;
      o["v_s"] = t.sigma * h / eta;
      if (t_jam < t_max) {
        o["regime"] = "flow_then_jam";
        o["t_jam"] = t_jam;
        o["t_end"] = t_jam + 1;
      } else {
        o["regime"] = "flow";
        o["censored"] = true;
        o["t_end"] = t_max;
      }
    } else {
      o["regime"] = phi < l_.j3 ? "slip_then_jam" : "jam";
      o["t_jam"] = 0.5 + rng.uniform();
      o["t_end"] = o["t_jam"].get<double>() + 1;
    }
    o["steps"] = static_cast<long>(o["t_end"].get<double>() / dt);
    return {false, o, nlohmann::json::object()};
  }

 private:
  SyntheticLines l_;
};

}  // namespace jamfarm::testing
