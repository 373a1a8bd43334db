// Does an adaptive campaign locate the lines for less than a uniform grid?
// Runs an adaptive spec, then uniform grids over the same phi range (the
// same protocols, the spec's run length), cheapest first, until one gives
// error bars as small as the adaptive campaign's on every line; prints the
// particle-steps and core-hours of both and their phi_J +- error
// (bench/README.md). The grids share one catalog: a denser grid adds only
// its new runs, and each grid's lines are fitted on its own runs alone.
//   build/bench/jamfarm_adaptive_vs_grid SPEC OUTDIR [--synthetic [--universes K]] [--threads N] [--max-ratio R]
// --synthetic: the stand-in engine with known lines of the tests (seconds);
// --universes K: K realizations of its noise (OUTDIR/universe-k each), and
// the median, least and largest ratio over them: one draw is one draw.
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
#include <map>
#include <set>
#include <string>

#include "aggregator/lines.hpp"
#include "aggregator/runs.hpp"
#include "aggregator/statistics.hpp"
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

// One comparison: the adaptive campaign, then the grids (candidate_grids),
// cheapest first, until one is as good or costs max_ratio x as much.
struct Comparison {
  Result adaptive, grid;
  std::optional<Grid> winner;
  double ratio() const { return grid.cost.particle_steps / adaptive.cost.particle_steps; }
};

Comparison compare(const CampaignSpec& spec, const std::string& spec_file, const std::string& out, const FarmOptions& o,
                   double max_ratio) {
  std::filesystem::create_directories(out);
  const AdaptiveSpec& a = *spec.adaptive;
  const AdaptiveTarget& target = a.targets.front();
  Comparison c;
  // (a) The adaptive campaign.
  {
    Catalog db(out + "/adaptive.db", Catalog::Access::read_write);
    const FarmReport r = run_campaign(spec, db, o);
    std::cerr << "adaptive: " << r.rounds << " rounds, " << r.adaptive_stop << "\n";
    c.adaptive = evaluate(db, [](const RunRecord&) { return true; });
  }
  // (b) Uniform grids: the first as good as the adaptive campaign wins.
  for (const Grid& g : candidate_grids(spec)) {
    // One catalog per run length (a task's T_max is part of its identity).
    const std::string gdb = out + "/grid-T" + std::to_string(static_cast<int>(g.t_max)) + ".db";
    json j = spec.canonical;
    j.erase("adaptive");
    j["axes"]["phi"] = {{"from", a.phi_min}, {"to", a.phi_max}, {"step", g.step}};
    j["axes"]["seeds"] = g.seeds;
    j["protocols"]["creep"]["T_max"] = g.t_max;
    const CampaignSpec gs = parse_campaign(j, spec_file + " (grid)", SpecOrigin::stored);
    const std::set<double> phis(gs.phi.begin(), gs.phi.end());
    Catalog db(gdb, Catalog::Access::read_write);
    run_campaign(gs, db, o);
    const Result r = evaluate(db, [&](const RunRecord& x) { return phis.count(x.phi) && x.seed <= g.seeds; });
    const std::string short_of = shortfall(r, c.adaptive, target);
    const bool as_good = short_of.empty();
    std::cerr << "grid step " << g.step << " x " << g.seeds << " seeds x T " << g.t_max << ": " << r.cost.runs << " runs, "
              << r.cost.particle_steps << " particle-steps, " << (as_good ? "as good" : "not yet: " + short_of) << "\n";
    c.grid = r;
    if (as_good) {
      c.winner = g;
      break;
    }
    if (r.cost.particle_steps > max_ratio * c.adaptive.cost.particle_steps) break;  // a lower bound is enough
  }
  return c;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::cerr << "usage: jamfarm_adaptive_vs_grid SPEC OUTDIR [--synthetic [--universes K]] [--threads N] [--max-ratio R]\n";
    return 2;
  }
  const std::string spec_file = argv[1], out = argv[2];
  bool synthetic = false;
  int threads = 0, universes = 1;
  double max_ratio = 8;
  for (int k = 3; k < argc; ++k) {
    if (!std::strcmp(argv[k], "--synthetic")) synthetic = true;
    if (!std::strcmp(argv[k], "--threads") && k + 1 < argc) threads = std::atoi(argv[++k]);
    if (!std::strcmp(argv[k], "--max-ratio") && k + 1 < argc) max_ratio = std::atof(argv[++k]);
    if (!std::strcmp(argv[k], "--universes") && k + 1 < argc) universes = std::max(1, std::atoi(argv[++k]));
  }
  if (universes > 1 && !synthetic) {
    std::cerr << "--universes draws other realizations of the synthetic engine's laws: it needs --synthetic\n";
    return 2;
  }
  const CampaignSpec spec = read_campaign(spec_file);
  if (!spec.adaptive || spec.adaptive->targets.size() != 1) {
    std::cerr << "the spec must be adaptive, at one (sigma, mu)\n";
    return 2;
  }
  const AdaptiveTarget& target = spec.adaptive->targets.front();
  std::vector<double> ratios;
  int lower_bounds = 0;
  // How far each campaign's lines fall from the synthetic truth, in errors.
  std::map<std::string, std::vector<double>> pulls;
  for (int u = 0; u < universes; ++u) {
    jamfarm::testing::SyntheticLines lines;
    lines.universe = static_cast<std::uint64_t>(u);
    jamfarm::testing::SyntheticExecutor fake(lines);
    FarmOptions o;
    o.code_version = "bench";
    o.threads = threads;
    o.progress = !synthetic;
    if (synthetic) o.executor = &fake;
    const std::string dir = universes > 1 ? out + "/universe-" + std::to_string(u) : out;
    if (universes > 1) std::printf("### universe %d\n\n", u);
    const Comparison c = compare(spec, spec_file, dir, o, max_ratio);
    print_table(target, c.adaptive, c.grid, c.winner);
    ratios.push_back(c.ratio());
    lower_bounds += !c.winner;
    for (Line l : kLines) {
      if (!target.wants(l)) continue;
      const double truth = l == Line::J1 ? lines.j1 : l == Line::J2 ? lines.j2 : lines.j3;
      for (const auto& [name, r] : {std::pair<std::string, const Result*>{"adaptive", &c.adaptive}, {"grid", &c.grid}}) {
        const LineFit& f = r->lines.fit(l);
        if (f.ok && f.phi_c_err > 0) pulls[name + " " + line_name(l)].push_back((f.phi_c - truth) / f.phi_c_err);
      }
    }
    if (universes > 1) std::printf("\n");
  }
  if (universes > 1) {
    std::sort(ratios.begin(), ratios.end());
    std::printf("particle-steps, grid / adaptive, over %d universes: median %.2f, min %.2f, max %.2f (%d of them lower "
                "bounds: no grid tried was as good)\n",
                universes, ratios[ratios.size() / 2], ratios.front(), ratios.back(), lower_bounds);
    if (synthetic) {
      std::printf("\n| lines | located | mean (phi_c - truth) / error | within 2 errors |\n| --- | --- | --- | --- |\n");
      for (const auto& [name, v] : pulls) {
        const auto within = std::count_if(v.begin(), v.end(), [](double z) { return std::abs(z) <= 2; });
        std::printf("| %s | %zu | %+.2f | %ld |\n", name.c_str(), v.size(), mean_std(v).mean, static_cast<long>(within));
      }
    }
  }
  return 0;
}
