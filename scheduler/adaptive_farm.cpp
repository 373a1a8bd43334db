// The round loop of adaptive campaigns (farm.hpp): propose from the completed
// rounds, store the round and its tasks in one transaction, run them.
#include <iomanip>
#include <iostream>

#include "aggregator/line.hpp"
#include "aggregator/runs.hpp"
#include "scheduler/farm.hpp"
#include "scheduler/tasks.hpp"

namespace jamfarm {

using nlohmann::json;

RoundPlan next_round(const CampaignSpec& spec, Catalog& catalog, int bootstrap) {
  const int last = catalog.last_round().value_or(0);
  return propose_round(spec, last + 1, read_runs(catalog), placed_tasks(catalog.tasks()), catalog.spent(), bootstrap);
}

namespace {

void print_lines(const RoundPlan& plan) {
  for (const auto& s : plan.lines) {
    std::cerr << "jamfarm:   sigma " << s.sigma << " mu " << s.mu << " " << line_name(s.line) << ": ";
    if (s.ok)
      std::cerr << s.estimate() << (s.met() ? " (met, " : " (target ") << s.precision
                << (s.confirmed ? "" : "; " + s.note) << ")";
    else
      std::cerr << "not located yet (" << s.note << ")";
    std::cerr << "\n";
  }
}

}  // namespace

std::optional<FarmPlan> add_next_round(const CampaignSpec& spec, Catalog& catalog, const FarmOptions& o, double dV,
                                       FarmReport& report) {
  const RoundPlan plan = next_round(spec, catalog, o.bootstrap);
  report.lines = plan.lines;
  report.rounds = plan.round - 1;
  if (o.progress) {
    std::cerr << "jamfarm: after round " << plan.round - 1 << ":\n";
    print_lines(plan);
  }
  if (plan.stop != RoundPlan::Stop::none) {
    report.adaptive_stop = std::string(to_string(plan.stop)) + ": " + plan.stop_text;
    if (o.progress) std::cerr << "jamfarm: adaptive campaign ends: " << report.adaptive_stop << "\n";
    return std::nullopt;
  }
  std::vector<TaskRecord> tasks;
  std::vector<std::string> reasons;
  std::map<std::string, json> packings;
  for (const Proposal& p : plan.proposals) {
    TaskPlan::Task t = make_task(spec, dV, {p.phi, p.sigma, p.mu}, p.seed, p.protocol, p.creep_t_max);
    packings[t.record.packing_hash] = t.packing;
    tasks.push_back(std::move(t.record));
    reasons.push_back(p.reason);
  }
  report.new_tasks += catalog.add_round(plan.round, tasks, reasons, plan.summary());
  if (o.progress) std::cerr << "jamfarm: round " << plan.round << ": " << tasks.size() << " runs\n";
  return runnable_plan(catalog, o, packings);
}

void run_rounds(const CampaignSpec& spec, Catalog& catalog, const FarmOptions& o, double dV, FarmReport& report) {
  while (auto plan = add_next_round(spec, catalog, o, dV, report)) {
    run_plan(spec, catalog, o, *plan, report);
    if (report.stopped) return;
  }
}

}  // namespace jamfarm
