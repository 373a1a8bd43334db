#include "scheduler/adaptive_spec.hpp"

#include <cmath>
#include <set>
#include <stdexcept>

namespace jamfarm {

using nlohmann::json;

double on_phi_grid(double phi) {
  const double k = std::round(phi / AdaptiveSpec::kPhiGrid);
  return std::stod(std::to_string(k * AdaptiveSpec::kPhiGrid));  // 0.6212, not 0.62120000000000003
}

std::vector<double> initial_phi(const AdaptiveSpec& a) {
  std::vector<double> v;
  const int n = a.initial_points;
  for (int k = 0; k < n; ++k)
    v.push_back(on_phi_grid(n == 1 ? a.phi_min : a.phi_min + (a.phi_max - a.phi_min) * k / (n - 1)));
  return v;
}

namespace {

constexpr double kMaxPrecision = 0.05, kMinPrecision = 1e-4;

// "lines": ["J1", ...] and "precision": a number or {"J1": ..., ...}.
void read_lines(const JsonReader& r, const json& j, const std::string& p, AdaptiveTarget& t) {
  if (const json* l = r.find(j, "lines")) {
    if (!l->is_array() || l->empty()) r.fail(p + ".lines", "expected a non-empty list of lines, e.g. [\"J1\", \"J2\", \"J3\"]");
    t.wanted = {false, false, false};
    for (std::size_t k = 0; k < l->size(); ++k) {
      const std::string path = p + ".lines[" + std::to_string(k) + "]";
      if (!(*l)[k].is_string()) r.fail(path, "expected \"J1\", \"J2\" or \"J3\"");
      try {
        const Line line = line_from_string((*l)[k].get<std::string>());
        if (t.wanted[static_cast<int>(line)]) r.fail(path, std::string("duplicate line ") + to_string(line));
        t.wanted[static_cast<int>(line)] = true;
      } catch (const std::invalid_argument& e) {
        r.fail(path, e.what());
      }
    }
  }
  if (const json* pr = r.find(j, "precision")) {
    if (pr->is_number()) {
      const double v = r.number(*pr, p + ".precision", kMinPrecision, kMaxPrecision);
      t.precision = {v, v, v};
    } else if (pr->is_object()) {
      r.only_keys(*pr, p + ".precision", {"J1", "J2", "J3"});
      for (Line l : kLines)
        t.precision[static_cast<int>(l)] =
            r.number(*pr, p + ".precision", to_string(l), t.precision[static_cast<int>(l)], kMinPrecision, kMaxPrecision);
    } else {
      r.fail(p + ".precision", "expected a number (phi) or {\"J1\": ..., \"J2\": ..., \"J3\": ...}");
    }
  }
}

}  // namespace

AdaptiveSpec read_adaptive(const JsonReader& r, const json& j, const std::vector<double>& sigma,
                           const std::vector<double>& mu, double creep_t_max) {
  const std::string p = "$.adaptive";
  if (!j.is_object()) r.fail(p, "expected an object (lines, precision, phi, seeds, budget, ...)");
  r.only_keys(j, p, {"lines", "precision", "phi", "initial_points", "seeds", "round_tasks", "max_rounds",
                     "t_max_limit", "budget", "targets"});
  AdaptiveSpec a;
  const json* range = r.find(j, "phi");
  if (!range) r.fail(p, "missing \"phi\": the range searched, {\"from\": ..., \"to\": ...}");
  if (!range->is_object()) r.fail(p + ".phi", "expected {\"from\": ..., \"to\": ...}");
  r.only_keys(*range, p + ".phi", {"from", "to"});
  if (!range->contains("from") || !range->contains("to")) r.fail(p + ".phi", "needs \"from\" and \"to\"");
  a.phi_min = r.number((*range)["from"], p + ".phi.from", 0.3, 0.74);
  a.phi_max = r.number((*range)["to"], p + ".phi.to", 0.3, 0.74);
  if (!(a.phi_max > a.phi_min)) r.fail(p + ".phi", "\"to\" must be above \"from\"");
  a.initial_points = static_cast<int>(r.integer(j, p, "initial_points", a.initial_points, 3, 100));
  if (const json* s = r.find(j, "seeds")) {
    if (!s->is_object()) r.fail(p + ".seeds", "expected {\"min\": ..., \"max\": ...}");
    r.only_keys(*s, p + ".seeds", {"min", "max"});
    a.seeds_min = static_cast<int>(r.integer(*s, p + ".seeds", "min", a.seeds_min, 1, 10000));
    a.seeds_max = static_cast<int>(r.integer(*s, p + ".seeds", "max", std::max(a.seeds_max, a.seeds_min), 1, 100000));
    if (a.seeds_max < a.seeds_min) r.fail(p + ".seeds.max", "must not be below \"min\"");
  }
  a.round_tasks = static_cast<int>(r.integer(j, p, "round_tasks", a.round_tasks, 1, 100000));
  a.max_rounds = static_cast<int>(r.integer(j, p, "max_rounds", a.max_rounds, 0, 1000));
  a.t_max_limit = r.number(j, p, "t_max_limit", 8 * creep_t_max, creep_t_max, 1e7);
  if (const json* b = r.find(j, "budget")) {
    if (!b->is_object()) r.fail(p + ".budget", "expected {\"particle_steps\", \"core_hours\", \"tasks\"}");
    r.only_keys(*b, p + ".budget", {"particle_steps", "core_hours", "tasks"});
    a.budget.particle_steps = r.number(*b, p + ".budget", "particle_steps", 0, 0, 1e20);
    a.budget.core_hours = r.number(*b, p + ".budget", "core_hours", 0, 0, 1e9);
    a.budget.tasks = r.integer(*b, p + ".budget", "tasks", 0, 0, 10000000);
  }
  AdaptiveTarget common;
  read_lines(r, j, p, common);
  for (double m : mu)
    for (double s : sigma) {
      AdaptiveTarget t = common;
      t.sigma = s;
      t.mu = m;
      a.targets.push_back(t);
    }
  if (const json* ts = r.find(j, "targets")) {
    // Per (sigma, mu) overrides; a point listed here must be on the axes.
    if (!ts->is_array()) r.fail(p + ".targets", "expected a list of {\"sigma\", \"mu\", \"lines\", \"precision\"}");
    std::set<std::pair<double, double>> seen;
    for (std::size_t k = 0; k < ts->size(); ++k) {
      const std::string tp = p + ".targets[" + std::to_string(k) + "]";
      const json& t = (*ts)[k];
      if (!t.is_object()) r.fail(tp, "expected {\"sigma\", \"mu\", \"lines\", \"precision\"}");
      r.only_keys(t, tp, {"sigma", "mu", "lines", "precision"});
      if (!t.contains("sigma") || !t.contains("mu")) r.fail(tp, "needs \"sigma\" and \"mu\"");
      const double s = r.number(t["sigma"], tp + ".sigma", 0, 1), m = r.number(t["mu"], tp + ".mu", 0, 10);
      if (!seen.insert({s, m}).second) r.fail(tp, "(sigma, mu) listed twice");
      AdaptiveTarget* target = nullptr;
      for (auto& x : a.targets)
        if (x.sigma == s && x.mu == m) target = &x;
      if (!target) r.fail(tp, "(sigma " + json(s).dump() + ", mu " + json(m).dump() + ") is not a point of the axes");
      read_lines(r, t, tp, *target);
    }
  }
  return a;
}

json adaptive_json(const AdaptiveSpec& a) {
  json targets = json::array();
  for (const auto& t : a.targets) {
    json lines = json::array(), precision = json::object();
    for (Line l : kLines)
      if (t.wants(l)) {
        lines.push_back(to_string(l));
        precision[to_string(l)] = t.precision_of(l);
      }
    targets.push_back({{"sigma", t.sigma}, {"mu", t.mu}, {"lines", lines}, {"precision", precision}});
  }
  return {{"phi", {{"from", a.phi_min}, {"to", a.phi_max}}},
          {"initial_points", a.initial_points},
          {"seeds", {{"min", a.seeds_min}, {"max", a.seeds_max}}},
          {"round_tasks", a.round_tasks},
          {"max_rounds", a.max_rounds},
          {"t_max_limit", a.t_max_limit},
          {"budget", {{"particle_steps", a.budget.particle_steps}, {"core_hours", a.budget.core_hours}, {"tasks", a.budget.tasks}}},
          {"targets", targets}};
}

}  // namespace jamfarm
