// jamfarm status: what a catalog holds, what is running (or left stale), the
// stored calibrations, an adaptive campaign's rounds and lines, the failures.
// Built once as JSON (`--json`), printed from it as text.
#include <iomanip>
#include <iostream>
#include <map>

#include "aggregator/line.hpp"
#include "app/commands.hpp"
#include "catalog/catalog.hpp"
#include "catalog/writer_lock.hpp"
#include "scheduler/farm.hpp"

namespace jamfarm::app {

namespace {

using nlohmann::json;

json line_json(const LineStatus& l) {
  json j{{"sigma", l.sigma}, {"mu", l.mu}, {"line", line_name(l.line)}, {"located", l.ok}, {"precision", l.precision}};
  if (l.ok) {
    j["phi_c"] = l.phi_c;
    j["error"] = l.error;
    j["error_below"] = l.error_below;
    j["error_above"] = l.error_above;
    j["met"] = l.met();
    j["confirmed"] = l.confirmed;
    if (!l.confirmed) j["note"] = l.note;
  } else {
    j["note"] = l.note;
  }
  if (!l.flowing_fraction.empty()) j["flowing_fraction"] = l.flowing_fraction;
  if (!l.pressure_cusp.empty()) j["pressure_cusp"] = l.pressure_cusp;
  if (!l.divergence.empty()) j["divergence"] = l.divergence;
  if (!l.out_of_reach.empty()) j["out_of_reach"] = l.out_of_reach;
  return j;
}

// An adaptive campaign: the rounds, the estimates, what the next round adds.
std::optional<json> adaptive_status(Catalog& catalog) {
  const auto round = catalog.last_round();
  const auto spec_text = catalog.latest_spec();
  if (!round || !spec_text) return std::nullopt;
  const CampaignSpec spec = parse_campaign(json::parse(*spec_text), "stored spec", SpecOrigin::stored);
  if (!spec.adaptive) return std::nullopt;
  std::map<int, std::pair<int, int>> by_round;  // round -> (tasks, finished)
  for (const auto& t : catalog.round_tasks()) {
    auto& [n, finished] = by_round[t.round];
    ++n;
    finished += t.status == "done" || t.status == "failed";
  }
  json a{{"rounds", json::array()}, {"lines", json::array()}};
  for (const auto& [r, c] : by_round) a["rounds"].push_back({{"round", r}, {"tasks", c.first}, {"finished", c.second}});
  const bool complete = by_round.count(*round) && by_round[*round].second == by_round[*round].first;
  const RoundPlan next = next_round(spec, catalog);
  for (const auto& l : next.lines) a["lines"].push_back(line_json(l));
  if (!complete) {
    a["running_round"] = *round;
  } else if (next.stop != RoundPlan::Stop::none) {
    a["stop"] = {{"why", to_string(next.stop)}, {"text", next.stop_text}};
  } else {
    std::map<std::string, int> reasons;
    for (const auto& p : next.proposals) ++reasons[p.reason];
    json n = json::array();
    for (const auto& [why, count] : reasons) n.push_back({{"reason", why}, {"runs", count}});
    a["next"] = {{"round", next.round}, {"runs", next.proposals.size()}, {"by_reason", n}};
  }
  return a;
}

// "from their checkpoints", "from the start: none has a checkpoint", "2 from their checkpoints, 1 from the start"
std::string stale_restart_text(std::int64_t stale, std::int64_t checkpointed) {
  if (checkpointed == stale) return "from their checkpoints";
  if (checkpointed == 0) return "from the start: none has a checkpoint";
  return std::to_string(checkpointed) + " from their checkpoints, " + std::to_string(stale - checkpointed) +
         " from the start";
}

json status_json(const std::string& db) {
  Catalog catalog(db, Catalog::Access::read_only);
  json s{{"catalog", db}, {"campaign", catalog.campaign_name().value_or("")}};
  std::map<std::pair<double, double>, std::map<std::string, std::int64_t>> rows;
  std::map<std::string, std::int64_t> total{{"pending", 0}, {"running", 0}, {"done", 0}, {"failed", 0}};
  for (const auto& c : catalog.status_counts()) {
    rows[{c.sigma, c.mu}][c.status] += c.count;
    total[c.status] += c.count;
  }
  s["points"] = json::array();
  for (const auto& [k, m] : rows) {
    json r{{"sigma", k.first}, {"mu", k.second}};
    for (const char* st : {"pending", "running", "done", "failed"}) r[st] = m.count(st) ? m.at(st) : 0;
    s["points"].push_back(r);
  }
  s["total"] = total;
  s["calibrations"] = json::array();
  for (auto c : catalog.calibrations()) {
    c.erase("probes");
    if (!c.contains("criterion")) c["criterion"] = "all_seeds";
    s["calibrations"].push_back(c);
  }
  const auto writer = WriterLock::holder(db);
  s["writer"] = writer ? json(*writer) : json(nullptr);
  s["stale_running"] = writer ? 0 : total["running"];
  // Which of them resume from a checkpoint (the rest start again: a slim
  // --drop-checkpoints copy, or a run killed before its first checkpoint).
  std::int64_t checkpointed = 0;
  if (!writer)
    for (const auto& t : catalog.tasks())
      if (t.status == "running" && catalog.has_checkpoint(t.id)) ++checkpointed;
  s["stale_checkpointed"] = checkpointed;
  const Spent spent = catalog.spent();
  s["spent"] = {{"particle_steps", spent.particle_steps}, {"core_hours", spent.core_hours}, {"tasks", spent.tasks}};
  if (auto a = adaptive_status(catalog)) s["adaptive"] = *a;
  s["failures"] = json::array();
  for (const auto& t : catalog.tasks())
    if (t.status == "failed")
      s["failures"].push_back({{"task", t.id}, {"protocol", t.protocol}, {"phi", t.phi}, {"sigma", t.sigma},
                               {"mu", t.mu}, {"seed", t.seed}, {"attempts", t.attempts}, {"error", t.error}});
  return s;
}

void print_adaptive(const json& a) {
  std::cout << "adaptive rounds:";
  for (const auto& r : a["rounds"]) std::cout << " " << r["round"] << " (" << r["finished"] << "/" << r["tasks"] << " finished)";
  std::cout << "\n  the lines from the finished runs:\n" << std::setprecision(4);
  for (const auto& l : a["lines"]) {
    std::cout << "    sigma " << l["sigma"].get<double>() << " mu " << l["mu"].get<double>() << " "
              << l["line"].get<std::string>() << ": ";
    if (l["located"])
      std::cout << estimate_text(l["phi_c"].get<double>(), l["error_below"].get<double>(),
                                 l["error_above"].get<double>(), 4)
                << (l["met"] ? " (met" : " (target")
                << " +-" << l["precision"].get<double>()
                << (l.value("confirmed", true) ? "" : "; " + l["note"].get<std::string>()) << ")\n";
    else
      std::cout << "not located (" << l["note"].get<std::string>() << ")\n";
    if (l.contains("flowing_fraction"))
      std::cout << "      half the packings flow at: " << l["flowing_fraction"].get<std::string>() << "\n";
    if (l.contains("pressure_cusp"))
      std::cout << "      the jammed packings' pressure has its cusp at: " << l["pressure_cusp"].get<std::string>() << "\n";
    if (l.contains("divergence")) std::cout << "      its t_jam: " << l["divergence"].get<std::string>() << "\n";
    if (l.contains("out_of_reach"))
      std::cout << "      out of the spec's reach: " << l["out_of_reach"].get<std::string>() << "\n";
  }
  if (a.contains("running_round")) {
    const int r = a["running_round"];
    std::cout << "  round " << r << " is still running; its results decide round " << r + 1 << "\n";
  } else if (a.contains("stop")) {
    std::cout << "  finished: " << a["stop"]["why"].get<std::string>() << ": " << a["stop"]["text"].get<std::string>()
              << "\n";
  } else {
    std::cout << "  round " << a["next"]["round"] << " would add " << a["next"]["runs"] << " runs (jamfarm resume):\n";
    for (const auto& n : a["next"]["by_reason"]) std::cout << "    " << n["runs"] << " x " << n["reason"].get<std::string>() << "\n";
  }
}

void print_status(const json& s) {
  std::cout << s["catalog"].get<std::string>() << ": campaign \"" << s["campaign"].get<std::string>() << "\"\n";
  std::cout << "  sigma       mu      pending running done failed\n";
  for (const auto& r : s["points"])
    std::cout << "  " << std::setw(10) << r["sigma"].get<double>() << "  " << std::setw(6) << r["mu"].get<double>()
              << "  " << std::setw(7) << r["pending"].get<std::int64_t>() << " " << std::setw(7)
              << r["running"].get<std::int64_t>() << " " << std::setw(4) << r["done"].get<std::int64_t>() << " "
              << std::setw(6) << r["failed"].get<std::int64_t>() << "\n";
  const json& t = s["total"];
  std::cout << "  total: " << t["pending"] << " pending, " << t["running"] << " running, " << t["done"] << " done, "
            << t["failed"] << " failed\n";
  for (const auto& c : s["calibrations"]) {
    // dV exactly as stored: give it to "fixed" mode (or run-one --dv) to reuse it.
    std::cout << "  phi calibration: N_max " << c["n_max"] << " (nominal phi " << fixed_text(c["phi_nominal_max"].get<double>(), 4) << "), dV "
              << c["dV"].dump() << " D^3, criterion " << c["criterion"].get<std::string>();
    if (c.contains("seed_n_max")) std::cout << ", each seed's N_max " << c["seed_n_max"].dump();
    std::cout << "\n";
  }
  std::cout << std::setprecision(3) << "  spent: " << s["spent"]["particle_steps"].get<double>()
            << " particle-steps, " << s["spent"]["core_hours"].get<double>() << " core-hours\n";
  if (!s["writer"].is_null())
    std::cout << "  being written by " << s["writer"].get<std::string>() << "\n";
  else if (s["stale_running"].get<std::int64_t>() > 0)
    std::cout << "  the " << s["stale_running"] << " running tasks are stale: the process that ran them is gone "
              << "(stopped or killed); jamfarm resume --db " << s["catalog"].get<std::string>() << " runs them again ("
              << stale_restart_text(s["stale_running"].get<std::int64_t>(), s["stale_checkpointed"].get<std::int64_t>())
              << ")\n";
  if (s.contains("adaptive")) print_adaptive(s["adaptive"]);
  if (!s["failures"].empty()) std::cout << "failures:\n";
  for (const auto& f : s["failures"])
    std::cout << "  task " << f["task"] << " (" << f["protocol"].get<std::string>() << ", phi " << f["phi"].get<double>()
              << ", sigma " << f["sigma"].get<double>() << ", mu " << f["mu"].get<double>() << ", seed " << f["seed"]
              << ", attempts " << f["attempts"] << "): " << f["error"].get<std::string>() << "\n";
}

}  // namespace

void add_status_command(CLI::App& app) {
  auto db = std::make_shared<std::string>();
  auto as_json = std::make_shared<bool>(false);
  auto* c = app.add_subcommand("status", "Task counts by status and by (sigma, mu), the stored calibrations, what "
                                         "is running or stale, an adaptive campaign's lines, the failures");
  c->add_option("--db", *db, "catalog file")->required()->check(CLI::ExistingFile);
  c->add_flag("--json", *as_json, "the same as one JSON object (docs/catalog.md)");
  c->callback([=] {
    const json s = status_json(*db);
    if (*as_json)
      std::cout << s.dump(1) << "\n";
    else
      print_status(s);
  });
}

}  // namespace jamfarm::app
