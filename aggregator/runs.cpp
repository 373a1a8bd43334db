#include "aggregator/runs.hpp"

#include <nlohmann/json.hpp>

#include "catalog/catalog.hpp"

namespace jamfarm {

std::vector<RunRecord> read_runs(Catalog& catalog) {
  std::lock_guard lock(catalog.mutex());
  sql::Statement q(catalog.db(),
                   "SELECT t.id, t.protocol, t.phi, t.sigma, t.mu, t.seed, o.json FROM tasks t JOIN outcomes o ON "
                   "o.task_id = t.id ORDER BY t.sigma, t.mu, t.phi, t.seed, t.protocol");
  std::vector<RunRecord> out;
  auto opt = [](const nlohmann::json& j, const char* k) {
    return j.contains(k) && j[k].is_number() ? std::optional<double>(j[k].get<double>()) : std::nullopt;
  };
  while (q.step()) {
    RunRecord r;
    r.task = q.integer(0);
    r.protocol = q.text(1);
    r.phi = q.real(2);
    r.sigma = q.real(3);
    r.mu = q.real(4);
    r.seed = static_cast<long>(q.integer(5));
    const nlohmann::json o = nlohmann::json::parse(q.text(6));
    r.regime = o.value("regime", "none");
    r.v_s = opt(o, "v_s");
    r.eta = opt(o, "eta");
    r.t_jam = opt(o, "t_jam");
    r.slip = opt(o, "slip");
    r.G = opt(o, "G");
    r.censored = o.value("censored", false);
    r.t_end = o.value("t_end", 0.0);
    r.Z = o.value("Z", 0.0);
    r.P = o.value("P", 0.0);
    if (o.contains("flowing") && o["flowing"].is_object()) {
      r.Z_flowing = o["flowing"].value("Z", 0.0);
      r.P_flowing = o["flowing"].value("P", 0.0);
    }
    r.ordered = o.value("ordered", false);
    out.push_back(r);
  }
  return out;
}

}  // namespace jamfarm
