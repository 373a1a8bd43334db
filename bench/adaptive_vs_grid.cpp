// Does an adaptive campaign locate the lines for less than a uniform grid?
// Runs an adaptive spec, then uniform grids over the same phi range (the
// same protocols, the spec's run length), cheapest first, until one gives
// error bars as small as the adaptive campaign's on every line; prints the
// particle-steps and core-hours of both and their phi_J +- error
// (bench/README.md). The grids share one catalog: a denser grid adds only
// its new runs, and each grid's lines are fitted on its own runs alone.
//   build/bench/jamfarm_adaptive_vs_grid SPEC OUTDIR [--synthetic] [--threads N] [--max-ratio R]
// --synthetic: the stand-in engine with known lines of the tests (seconds).
// --max-ratio: give up once a grid costs R times the adaptive campaign and is
// still not as good (the ratio is then a lower bound; default 8).
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>
#include <string>

#include "aggregator/lines.hpp"
#include "aggregator/runs.hpp"
#include "scheduler/farm.hpp"
#include "tests/synthetic_executor.hpp"

using namespace jamfarm;
using nlohmann::json;

namespace {

struct Cost {
  double particle_steps = 0, core_hours = 0;
  int runs = 0;
};

// Runs, cost and lines of a subset of a catalog's runs.
struct Result {
  Cost cost;
  PhaseLines lines;
};

Result evaluate(Catalog& catalog, const std::function<bool(const RunRecord&)>& keep) {
  Result r;
  std::vector<RunRecord> runs;
  for (const auto& x : read_runs(catalog))
    if (keep(x)) runs.push_back(x);
  // Cost of those runs: steps x grains and wall time, from the catalog.
  std::set<std::int64_t> ids;
  for (const auto& x : runs) ids.insert(x.task);
  for (const FinishedRun& f : catalog.finished_runs())
    if (ids.count(f.task)) {
      r.cost.particle_steps += f.particle_steps;
      r.cost.core_hours += f.wall_seconds / 3600;
      ++r.cost.runs;
    }
  LineOptions lo;
  r.lines = fit_lines(runs, lo);
  return r;
}

std::string line_text(const LineFit& f) {
  if (!f.ok) return "not located";
  char b[64];
  std::snprintf(b, sizeof b, "%.4f +- %.4f", f.phi_c, f.phi_c_err);
  return b;
}

struct Grid {
  double step;
  int seeds;
  double t_max;
  double size;  // runs x run length: the order they are tried in
};

// Uniform grids, cheapest first: step in {4, 2, 1, 1/2} x the finest
// precision, seeds in {1, 2, 4, 8, 16} x seeds.min, creep runs of 1, 2 or
// 4 x the spec's T_max (the adaptive campaign may run longer where jams are
// rare).
std::vector<Grid> candidate_grids(const CampaignSpec& spec) {
  const AdaptiveSpec& a = *spec.adaptive;
  const AdaptiveTarget& target = a.targets.front();
  double finest = 1;
  for (Line l : kLines)
    if (target.wants(l)) finest = std::min(finest, target.precision_of(l));
  std::vector<Grid> grids;
  const double t0 = spec.protocol_specs.creep.stop.t_max;
  for (double f : {4.0, 2.0, 1.0, 0.5})
    for (int m : {1, 2, 4, 8, 16})
      for (double tf : {1.0, 2.0, 4.0}) {
        if (tf * t0 > a.t_max_limit) continue;
        const double step = on_phi_grid(f * finest);
        const double points = std::floor((a.phi_max - a.phi_min) / step + 1e-9) + 1;
        grids.push_back({step, m * a.seeds_min, tf * t0, points * m * a.seeds_min * (1 + tf)});
      }
  std::stable_sort(grids.begin(), grids.end(), [](const Grid& x, const Grid& y) { return x.size < y.size; });
  return grids;
}

// The lines a grid does not locate as well as the adaptive campaign (to at
// most its error, or its target when it did better), each with why; empty
// when the grid is as good on every targeted line.
std::string shortfall(const Result& r, const Result& adaptive, const AdaptiveTarget& target) {
  std::string out;
  for (Line l : kLines) {
    if (!target.wants(l)) continue;
    const LineFit &fg = r.lines.fit(l), &fa = adaptive.lines.fit(l);
    const double wanted = fa.ok ? std::max(fa.phi_c_err, target.precision_of(l)) : target.precision_of(l);
    // (Errors held at a bracket are half its width on the 1e-4 grid: equal
    // up to round-off counts as equal.)
    if (fg.ok && fg.phi_c_err <= wanted * (1 + 1e-9)) continue;
    char b[96];
    if (fg.ok)
      std::snprintf(b, sizeof b, "%s %.4f +- %.3g > %.3g", line_name(l), fg.phi_c, fg.phi_c_err, wanted);
    else
      std::snprintf(b, sizeof b, "%s not located", line_name(l));
    out += (out.empty() ? "" : ", ") + std::string(b);
  }
  return out;
}

void print_table(const AdaptiveTarget& target, const Result& adaptive, const Result& grid,
                 const std::optional<Grid>& winner) {
  std::printf("| campaign | runs | particle-steps | core-hours |");
  for (Line l : kLines)
    if (target.wants(l)) std::printf(" %s |", line_name(l));
  std::printf("\n| --- | --- | --- | --- |");
  for (Line l : kLines)
    if (target.wants(l)) std::printf(" --- |");
  auto row = [&](const std::string& name, const Result& r) {
    std::printf("\n| %s | %d | %.3g | %.3g |", name.c_str(), r.cost.runs, r.cost.particle_steps, r.cost.core_hours);
    for (Line l : kLines)
      if (target.wants(l)) std::printf(" %s |", line_text(r.lines.fit(l)).c_str());
  };
  row("adaptive", adaptive);
  char name[96];
  if (winner)
    std::snprintf(name, sizeof name, "grid, step %g, %d seeds, T_max %g", winner->step, winner->seeds, winner->t_max);
  else
    std::snprintf(name, sizeof name, "densest grid tried (not as good)");
  row(name, grid);
  std::printf("\n\nparticle-steps, grid / adaptive: %.2f%s\n", grid.cost.particle_steps / adaptive.cost.particle_steps,
              winner ? "" : " (a lower bound: no grid tried was as good)");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::cerr << "usage: jamfarm_adaptive_vs_grid SPEC OUTDIR [--synthetic] [--threads N]\n";
    return 2;
  }
  const std::string spec_file = argv[1], out = argv[2];
  bool synthetic = false;
  int threads = 0;
  double max_ratio = 8;
  for (int k = 3; k < argc; ++k) {
    if (!std::strcmp(argv[k], "--synthetic")) synthetic = true;
    if (!std::strcmp(argv[k], "--threads") && k + 1 < argc) threads = std::atoi(argv[++k]);
    if (!std::strcmp(argv[k], "--max-ratio") && k + 1 < argc) max_ratio = std::atof(argv[++k]);
  }
  std::filesystem::create_directories(out);
  const CampaignSpec spec = read_campaign(spec_file);
  if (!spec.adaptive || spec.adaptive->targets.size() != 1) {
    std::cerr << "the spec must be adaptive, at one (sigma, mu)\n";
    return 2;
  }
  const AdaptiveSpec& a = *spec.adaptive;
  const AdaptiveTarget& target = a.targets.front();
  jamfarm::testing::SyntheticExecutor fake;
  FarmOptions o;
  o.code_version = "bench";
  o.threads = threads;
  o.progress = !synthetic;
  if (synthetic) o.executor = &fake;

  // (a) The adaptive campaign.
  const std::string adb = out + "/adaptive.db";
  Result adaptive;
  {
    Catalog c(adb, Catalog::Access::read_write);
    const FarmReport r = run_campaign(spec, c, o);
    std::cerr << "adaptive: " << r.rounds << " rounds, " << r.adaptive_stop << "\n";
    adaptive = evaluate(c, [](const RunRecord&) { return true; });
  }

  // (b) Uniform grids, cheapest first (candidate_grids): the first as good
  // as the adaptive campaign wins.
  const std::vector<Grid> grids = candidate_grids(spec);
  std::optional<Grid> winner;
  Result grid;
  for (const Grid& g : grids) {
    // One catalog per run length (a task's T_max is part of its identity).
    const std::string gdb = out + "/grid-T" + std::to_string(static_cast<int>(g.t_max)) + ".db";
    json j = spec.canonical;
    j.erase("adaptive");
    j["axes"]["phi"] = {{"from", a.phi_min}, {"to", a.phi_max}, {"step", g.step}};
    j["axes"]["seeds"] = g.seeds;
    j["protocols"]["creep"]["T_max"] = g.t_max;
    const CampaignSpec gs = parse_campaign(j, spec_file + " (grid)", SpecOrigin::stored);
    const std::set<double> phis(gs.phi.begin(), gs.phi.end());
    Catalog c(gdb, Catalog::Access::read_write);
    run_campaign(gs, c, o);
    const Result r = evaluate(c, [&](const RunRecord& x) { return phis.count(x.phi) && x.seed <= g.seeds; });
    const std::string short_of = shortfall(r, adaptive, target);
    const bool as_good = short_of.empty();
    std::cerr << "grid step " << g.step << " x " << g.seeds << " seeds x T " << g.t_max << ": " << r.cost.runs << " runs, "
              << r.cost.particle_steps << " particle-steps, " << (as_good ? "as good" : "not yet: " + short_of) << "\n";
    if (as_good) {
      winner = g;
      grid = r;
      break;
    }
    grid = r;
    if (r.cost.particle_steps > max_ratio * adaptive.cost.particle_steps) break;  // a lower bound is enough
  }

  print_table(target, adaptive, grid, winner);
  return 0;
}
