#include "scheduler/tasks.hpp"

#include <xxhash.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string_view>

#include "engine/random.hpp"

namespace jamfarm {

using nlohmann::json;

std::string content_hash(const std::string& text) {
  const XXH128_hash_t h = XXH3_128bits(text.data(), text.size());
  char buf[33];
  std::snprintf(buf, sizeof buf, "%016llx%016llx", static_cast<unsigned long long>(h.high64),
                static_cast<unsigned long long>(h.low64));
  return buf;
}

std::uint64_t content_hash64(const std::string& text) { return XXH3_64bits(text.data(), text.size()); }

json calibration_params(const CampaignSpec& spec) {
  const json& c = spec.canonical;
  json m = c["model"];
  return {{"what", "phi_calibration"}, {"geometry", c["geometry"]}, {"model", m}, {"preparation", c["preparation"]},
          {"calibration", c["phi_calibration"]}, {"engine", c["engine"]}};
}

namespace {
json packing_params(const CampaignSpec& spec, double dV, double phi, double mu, long seed) {
  const json& c = spec.canonical;
  json p{{"what", "packing"}, {"geometry", c["geometry"]}, {"model", c["model"]}, {"preparation", c["preparation"]},
         {"dV", dV}, {"phi", phi}, {"seed", seed}, {"engine", c["engine"]}};
  // The frictional protocol inflates with friction on: the packing depends on mu.
  if (spec.preparation.variant == PreparationSpec::Variant::friction) p["mu"] = mu;
  return p;
}
}  // namespace

namespace {
// A task's cost: the grains near jamming, and two plates of grains per D^2
// (random plates: a slab 1 D thick of a packing at 0.64; lattice plates at
// the default spacing).
constexpr double kPhiNearJamming = 0.65;
constexpr double kRandomPlateDensity = 1.25, kLatticePlateDensity = 0.56;
// A task's priority: runs near the expected transitions go to T_max, so
// those first (a Gaussian weight about the paper's phi_J2, width 0.03).
constexpr double kExpectedTransition = 0.625, kTransitionWidth = 0.03;
}  // namespace

namespace {
constexpr std::string_view kUnpackable = "the packing cannot be prepared: ";
}  // namespace

std::string unpackable_failure(const std::string& why) { return std::string(kUnpackable) + why; }

bool failed_unpackable(const TaskRecord& t) {
  return t.status == "failed" && t.error.starts_with(kUnpackable) && grains_do_not_fit(t.error);
}

double task_cost(const CampaignSpec& s) {
  const double area_grains = s.geometry.lx * s.geometry.ly;
  const double plate_density =
      s.preparation.plates.kind == PlateSpec::Kind::random ? kRandomPlateDensity : kLatticePlateDensity;
  const double particles = kPhiNearJamming * s.geometry.volume() / (std::numbers::pi / 6) + 2 * area_grains * plate_density;
  const double dt = s.model.dt;
  double t = 0;
  for (Protocol p : s.protocols) t += longest_run(p, s.protocol_specs, s.sigma.front());
  return particles * t / dt;
}

TaskPlan::Task make_task(const CampaignSpec& spec, double dV, const CampaignSpec::Point& pt, long seed,
                         const std::string& protocol, std::optional<double> creep_t_max) {
  const json& c = spec.canonical;
  TaskPlan::Task out;
  out.packing = packing_params(spec, dV, pt.phi, pt.mu, seed);
  const std::string pk_hash = content_hash(out.packing.dump());
  json protocol_params = c["protocols"][protocol];
  if (creep_t_max && protocol == "creep") protocol_params["T_max"] = *creep_t_max;
  // The task: a one-point campaign with the phi calibration fixed.
  json t{{"name", "task"},
         {"geometry", c["geometry"]},
         {"model", c["model"]},
         {"preparation", c["preparation"]},
         {"phi_calibration", {{"mode", "fixed"}, {"dV", dV}}},
         {"protocols", {{protocol, protocol_params}}},
         {"axes", {{"phi", {pt.phi}}, {"sigma", {pt.sigma}}, {"mu", {pt.mu}}, {"seeds", {seed}}}},
         {"engine", c["engine"]},
         {"checkpoint_minutes", c["checkpoint_minutes"]}};
  // checkpoint_minutes changes when, not what: it is no part of the identity.
  json identity = t;
  identity.erase("checkpoint_minutes");
  TaskRecord& r = out.record;
  r.hash = content_hash(identity.dump());
  r.params = t.dump();
  r.protocol = protocol;
  r.packing_hash = pk_hash;
  r.phi = pt.phi;
  r.sigma = pt.sigma;
  r.mu = pt.mu;
  r.seed = seed;
  const CampaignSpec one = parse_campaign(t, "task", SpecOrigin::stored);
  const double near = std::exp(-std::pow((pt.phi - kExpectedTransition) / kTransitionWidth, 2));
  r.priority = task_cost(one) * (0.5 + near);
  return out;
}

TaskPlan plan_tasks(const CampaignSpec& spec, double dV) {
  TaskPlan plan;
  for (const auto& pt : spec.points())
    for (long seed : spec.seeds)
      for (Protocol protocol : spec.protocols) {
        // An adaptive campaign measures G where its runs jam, round by round
        // (docs/adaptive.md), not on its initial grid.
        if (spec.adaptive && protocol == Protocol::modulus) continue;
        TaskPlan::Task t = make_task(spec, dV, pt, seed, to_string(protocol));
        plan.packings[t.record.packing_hash] = t.packing;
        plan.tasks.push_back(std::move(t.record));
      }
  return plan;
}

PreparedPacking prepare_from_params(const json& p, const EngineOptions& options, const std::atomic<bool>* stop) {
  // Re-read through the campaign parser: one place knows the fields.
  json spec{{"name", "packing"},
            {"geometry", p["geometry"]},
            {"model", p["model"]},
            {"preparation", p["preparation"]},
            {"phi_calibration", {{"mode", "fixed"}, {"dV", p["dV"]}}},
            {"protocols", {{"cycle", json::object()}}},
            {"axes", {{"phi", {p["phi"]}}, {"sigma", {0.0}}, {"mu", {p.value("mu", 0.0)}}, {"seeds", {p["seed"]}}}},
            {"engine", p["engine"]}};
  const CampaignSpec s = parse_campaign(spec, "packing", SpecOrigin::stored);
  ModelParams model = s.model;
  model.mu = p.value("mu", 0.0);
  const std::size_t n =
      grains_for_phi(s.geometry, p["phi"].get<double>(), p["dV"].get<double>(), s.preparation.sizes);
  const std::uint64_t seed = mix_seed(p["seed"].get<std::uint64_t>(), content_hash64(p.dump()));
  return prepare_packing(s.geometry, n, model, s.preparation, seed, options, stop);
}

}  // namespace jamfarm
