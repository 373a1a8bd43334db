#include "aggregator/runs.hpp"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "catalog/catalog.hpp"

namespace jamfarm {

std::vector<RunRecord> read_runs(Catalog& catalog) {
  std::vector<RunRecord> out;
  auto opt = [](const nlohmann::json& j, const char* k) {
    return j.contains(k) && j[k].is_number() ? std::optional<double>(j[k].get<double>()) : std::nullopt;
  };
  for (const FinishedRun& f : catalog.finished_runs()) {
    RunRecord r;
    r.task = f.task;
    r.protocol = f.protocol;
    r.phi = f.phi;
    r.sigma = f.sigma;
    r.mu = f.mu;
    r.seed = static_cast<long>(f.seed);
    const nlohmann::json o = nlohmann::json::parse(f.outcome);
    r.regime = o.value("regime", "none");
    r.v_s = opt(o, "v_s");
    r.eta = opt(o, "eta");
    r.t_jam = opt(o, "t_jam");
    r.slip = opt(o, "slip");
    r.unloaded_Z = opt(o, "unloaded_Z");
    r.G = opt(o, "G");
    if (o.contains("xi") && o["xi"].is_array() && !o["xi"].empty()) {
      double worst = 0;
      for (const auto& xi : o["xi"]) worst = std::max(worst, std::abs(xi.get<double>()));
      r.G_anisotropy = worst;
    }
    r.censored = o.value("censored", false);
    r.t_end = o.value("t_end", 0.0);
    r.Z = o.value("Z", 0.0);
    r.P = o.value("P", 0.0);
    if (o.contains("flowing") && o["flowing"].is_object()) {
      r.Z_flowing = o["flowing"].value("Z", 0.0);
      r.P_flowing = o["flowing"].value("P", 0.0);
    }
    r.ordered = o.value("ordered", false);
    r.at_rest = o.value("stop_reason", std::string()) != "relax_max";
    out.push_back(r);
  }
  return out;
}

}  // namespace jamfarm
