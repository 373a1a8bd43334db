// Does an adaptive campaign locate the lines for less than a uniform grid?
// Runs an adaptive spec, then uniform grids over the same phi range (the
// same protocols, the spec's run length), cheapest first, until one gives
// error bars as small as the adaptive campaign's on every line; prints the
// particle-steps and core-hours of both and their phi_J +- error
// (bench/README.md). The grids share one catalog: a denser grid adds only
// its new runs, and each grid's lines are fitted on its own runs alone. A
// grid whose creep runs all have longer twins in OUTDIR (the same runs with
// a longer T_max), jamming at too few phi for phi_J1, is not run: it cannot
// locate phi_J1 (jam_points_at_most).
//   build/bench/jamfarm_adaptive_vs_grid SPEC OUTDIR [--synthetic [--universes K [--first-universe F]] [--true-error]] [--threads N] [--max-ratio R] [--grid STEPxSEEDSxT ...]
// --synthetic: the stand-in engine with known lines of the tests (seconds);
// --universes K: K realizations of its noise (OUTDIR/universe-k each), and
// the median, least and largest ratio over them: one draw is one draw;
// --first-universe F: universes F .. F + K - 1 (another set than the one a
// rule was studied on).
// --true-error: the lines drawn off the phi grids in each universe, every
// grid up to --max-ratio run in each, and designs judged by how far their
// lines fall from the truth over the universes (rms), not by their own
// error bars: the cheapest grid as precise as the adaptive campaign.
// --max-ratio: give up once a grid costs R times the adaptive campaign and is
// still not as good (the ratio is then a lower bound; default 8). With the
// real engine a grid whose cost, estimated from the runs already made, is
// past R is not run (estimated_cost): the ladder does not pay for one grid
// beyond R to learn that it is.
// --grid STEPxSEEDSxT (repeatable): only these of the candidate grids, in
// cost order (a grid as good bounds the ratio from above; one not as good
// bounds nothing): where the whole ladder costs more core-hours than a
// session has, a likely grid tells whether the goal can hold at all.
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "aggregator/lines.hpp"
#include "aggregator/power_law_fit.hpp"
#include "aggregator/runs.hpp"
#include "aggregator/statistics.hpp"
#include "catalog/writer_lock.hpp"
#include "scheduler/farm.hpp"
#include "scheduler/tasks.hpp"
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
  bool is(const Grid& o) const {
    return std::abs(step - o.step) < 1e-9 && seeds == o.seeds && std::abs(t_max - o.t_max) < 1e-9;
  }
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

// A grid's campaign: the spec without its adaptive section, over the phi
// range on the grid's step, with its seeds and creep runs of its T_max.
CampaignSpec grid_spec(const CampaignSpec& spec, const std::string& spec_file, const Grid& g) {
  const AdaptiveSpec& a = *spec.adaptive;
  json j = spec.canonical;
  j.erase("adaptive");
  j["axes"]["phi"] = {{"from", a.phi_min}, {"to", a.phi_max}, {"step", g.step}};
  j["axes"]["seeds"] = g.seeds;
  j["protocols"]["creep"]["T_max"] = g.t_max;
  return parse_campaign(j, spec_file + " (grid)", SpecOrigin::stored);
}

// The grids' catalog of one run length in OUTDIR (a task's T_max is part of
// its identity, so each run length has its own).
std::string grid_catalog(const std::string& out, double t_max) {
  return out + "/grid-T" + std::to_string(static_cast<int>(t_max)) + ".db";
}

// The creep runs already in OUTDIR's grid catalogs (grid_catalog), by
// (phi on the 1e-4 grid, seed): each one's T_max, and whether its flow
// jammed or it tells nothing (failed other than unpackable, ran away).
struct TwinRun {
  double t_max;
  bool may_have_jammed;
};
using TwinRuns = std::map<std::pair<long, long>, std::vector<TwinRun>>;

long phi_key(double phi) { return std::lround(phi * 1e4); }

TwinRuns read_twin_runs(const std::string& out, const std::vector<Grid>& grids) {
  TwinRuns twins;
  std::set<double> run_lengths;
  for (const Grid& g : grids) run_lengths.insert(g.t_max);
  for (const double t : run_lengths) {
    const std::string path = grid_catalog(out, t);
    if (!std::filesystem::exists(path)) continue;
    Catalog db(path, Catalog::Access::read_only);
    std::map<std::int64_t, std::string> regime;
    for (const RunRecord& r : read_runs(db)) regime[r.task] = r.regime;
    for (const TaskRecord& task : db.tasks()) {
      if (task.protocol != "creep" || (task.status != "done" && task.status != "failed")) continue;
      // (A packing that cannot be prepared fails every run from it, whatever
      // its T_max: no run, no jam.)
      const auto it = regime.find(task.id);
      const bool may = !failed_unpackable(task) && (task.status == "failed" || it == regime.end() ||
                                                    it->second == "flow_then_jam" || it->second == "runaway");
      twins[{phi_key(task.phi), static_cast<long>(task.seed)}].push_back({t, may});
    }
  }
  return twins;
}

// At most how many phi of a grid can have a flow that jams, from runs
// already made; none when one of its runs has no twin as long. A creep run
// of T_max T is the first T of the same run with a longer T_max (their
// tasks differ in T_max alone; in the 8 x 8 x 8 catalogs every jam before T
// is the same jam at the same time: bench/README.md), so a grid's flows jam
// at no phi where none of their twins did. Grids dominate each other (finer
// step, more seeds, longer runs: a superset of the runs, each longer), and
// one that found fewer than kPowerLawMinPoints such phi leaves every grid
// it dominates unable to locate phi_J1: those need not be run.
std::optional<int> jam_points_at_most(const CampaignSpec& gs, const Grid& g, const TwinRuns& twins) {
  int points = 0;
  for (double phi : gs.phi) {
    bool may = false;
    for (long seed = 1; seed <= g.seeds; ++seed) {
      const auto it = twins.find({phi_key(phi), seed});
      if (it == twins.end()) return std::nullopt;
      const TwinRun* shortest = nullptr;  // of those as long: the fewest jams after T_max counted
      for (const TwinRun& t : it->second)
        if (t.t_max >= g.t_max && (!shortest || t.t_max < shortest->t_max)) shortest = &t;
      if (!shortest) return std::nullopt;
      may = may || shortest->may_have_jammed;
    }
    points += may;
  }
  return points;
}

// What a grid would cost, before it runs: each of its runs already in its
// catalog at its measured cost, each other one at the mean cost of the
// catalog's runs of its protocol at its phi (a creep run's cost depends on
// phi, where jams end it early, far more than on the seed), or at any phi
// when none has run there.
struct CostEstimate {
  double particle_steps = 0;
  int measured = 0, estimated = 0;  // runs
};

CostEstimate estimated_cost(const CampaignSpec& gs, const Grid& g, const std::string& gdb) {
  CostEstimate e;
  if (!std::filesystem::exists(gdb)) return e;
  Catalog db(gdb, Catalog::Access::read_only);
  using Key = std::tuple<std::string, long, long>;  // protocol, phi on the 1e-4 grid, seed
  std::map<Key, double> cost;
  std::map<std::pair<std::string, long>, std::pair<double, int>> at_phi;  // sum, runs
  std::map<std::string, std::pair<double, int>> anywhere;
  for (const FinishedRun& f : db.finished_runs()) {
    cost[{f.protocol, phi_key(f.phi), static_cast<long>(f.seed)}] = f.particle_steps;
    auto& p = at_phi[{f.protocol, phi_key(f.phi)}];
    auto& a = anywhere[f.protocol];
    p.first += f.particle_steps, ++p.second;
    a.first += f.particle_steps, ++a.second;
  }
  for (double phi : gs.phi)
    for (long seed = 1; seed <= g.seeds; ++seed)
      for (Protocol protocol : gs.protocols) {
        const std::string name = to_string(protocol);
        if (const auto it = cost.find({name, phi_key(phi), seed}); it != cost.end()) {
          e.particle_steps += it->second, ++e.measured;
          continue;
        }
        const auto p = at_phi.find({name, phi_key(phi)});
        const auto& [sum, runs] = p != at_phi.end() ? p->second : anywhere[name];
        if (runs > 0) e.particle_steps += sum / runs;
        ++e.estimated;
      }
  return e;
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
    char b[160];
    if (fg.ok)
      std::snprintf(b, sizeof b, "%s %.4f +- %.3g > %.3g", line_name(l), fg.phi_c, fg.phi_c_err, wanted);
    else  // (the reason up to its first colon: what kind of failure)
      std::snprintf(b, sizeof b, "%s not located (%s)", line_name(l), fg.reason.substr(0, fg.reason.find(':')).c_str());
    out += (out.empty() ? "" : ", ") + std::string(b);
  }
  return out;
}

// A markdown table's header: these columns, then one per targeted line
// (its name and `line_suffix`).
void print_header(const AdaptiveTarget& target, const std::vector<std::string>& columns, const std::string& line_suffix) {
  std::printf("|");
  for (const std::string& c : columns) std::printf(" %s |", c.c_str());
  for (Line l : kLines)
    if (target.wants(l)) std::printf(" %s%s |", line_name(l), line_suffix.c_str());
  std::printf("\n|");
  for (std::size_t k = 0; k < columns.size(); ++k) std::printf(" --- |");
  for (Line l : kLines)
    if (target.wants(l)) std::printf(" --- |");
}

// every_cheaper_tried: false under --grid, whose ratio is then an upper
// bound if a grid was as good, and no bound if none was. too_costly: grids
// not run because their estimated cost is past max_ratio; when none was as
// good, the ratio is then at least max_ratio (as far as the estimates hold).
void print_table(const AdaptiveTarget& target, const Result& adaptive, const Result& grid,
                 const std::optional<Grid>& winner, bool every_cheaper_tried, int ruled_out, int too_costly,
                 double max_ratio) {
  print_header(target, {"campaign", "runs", "particle-steps", "core-hours"}, "");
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
  if (grid.cost.runs > 0) row(name, grid);
  const char* bound = winner ? (every_cheaper_tried ? "" : " (an upper bound: the cheaper grids were not all tried)")
                             : (every_cheaper_tried ? " (a lower bound: no grid tried was as good)"
                                                    : " (no bound: only the grids named by --grid were tried)");
  const double ratio = grid.cost.particle_steps / adaptive.cost.particle_steps;
  if (!winner && every_cheaper_tried && too_costly > 0 && ratio < max_ratio)
    std::printf("\n\nparticle-steps, grid / adaptive: > %.2f (a lower bound: no grid tried was as good, and the others"
                " are ruled out or estimated to cost more)\n", max_ratio);
  else
    std::printf("\n\nparticle-steps, grid / adaptive: %.2f%s\n", ratio, bound);
  if (ruled_out > 0)
    std::printf("(%d grids not run: the runs already made with their T_max or longer jam at too few phi for phi_J1)\n",
                ruled_out);
  if (too_costly > 0)
    std::printf("(%d grids not run: their cost, estimated from the runs already made, is past --max-ratio)\n", too_costly);
}

// One comparison: the adaptive campaign, then the grids (candidate_grids),
// cheapest first, until one is as good or costs max_ratio x as much (or is
// estimated to: that one is not run, and the cheaper ones after it still are).
// every_grid: go on past the first grid as good, up to max_ratio x the
// adaptive campaign's cost, keeping each grid's result (the true-error
// comparison judges designs over universes, not one draw's error bars).
struct Comparison {
  Result adaptive, grid;
  std::optional<Grid> winner;
  std::vector<std::pair<Grid, Result>> grids;
  int skipped = 0;     // grids not run: their runs' twins as long or longer rule out phi_J1
  int too_costly = 0;  // grids not run: estimated past max_ratio (estimated_cost)
  double ratio() const { return grid.cost.particle_steps / adaptive.cost.particle_steps; }
};

Comparison compare(const CampaignSpec& spec, const std::string& spec_file, const std::string& out, const FarmOptions& o,
                   double max_ratio, bool every_grid, const std::vector<Grid>& picked) {
  std::filesystem::create_directories(out);
  const AdaptiveTarget& target = spec.adaptive->targets.front();
  Comparison c;
  // (a) The adaptive campaign.
  {
    const WriterLock lock(out + "/adaptive.db");  // a second bench on OUTDIR is refused, as a second `jamfarm run` is
    Catalog db(out + "/adaptive.db", Catalog::Access::read_write);
    const FarmReport r = run_campaign(spec, db, o);
    std::cerr << "adaptive: " << r.rounds << " rounds, " << r.adaptive_stop << "\n";
    c.adaptive = evaluate(db, [](const RunRecord&) { return true; });
  }
  // (b) Uniform grids: the first as good as the adaptive campaign wins.
  // Grids ruled out by their runs' longer twins are not run (jam_points_at_most):
  // not for the synthetic engine, which draws each task afresh (its runs are
  // not prefixes of each other), nor when every grid is judged over universes.
  const bool rule_out = !o.executor && !every_grid && target.wants(Line::J1);
  const std::vector<Grid> grids = candidate_grids(spec);
  const TwinRuns twins = rule_out ? read_twin_runs(out, grids) : TwinRuns{};
  for (const Grid& g : grids) {
    if (!picked.empty() && std::none_of(picked.begin(), picked.end(), [&](const Grid& p) { return p.is(g); })) continue;
    const CampaignSpec gs = grid_spec(spec, spec_file, g);
    if (const auto jam_points = rule_out ? jam_points_at_most(gs, g, twins) : std::nullopt;
        jam_points && *jam_points < kPowerLawMinPoints) {
      std::cerr << "grid step " << g.step << " x " << g.seeds << " seeds x T " << g.t_max
                << ": not run, not as good: phi_J1 not located (its flows can jam at " << *jam_points
                << " phi at most, by the runs already made with its T_max or longer; a fit needs " << kPowerLawMinPoints << ")\n";
      ++c.skipped;
      continue;
    }
    const std::string gdb = grid_catalog(out, g.t_max);
    // Only the real engine's grids are estimated: they cost core-hours, and
    // the ladder would otherwise learn that a grid was past max_ratio only
    // after running it (the synthetic grids cost seconds).
    if (!o.executor) {
      const CostEstimate e = estimated_cost(gs, g, gdb);
      const double ratio = e.particle_steps / c.adaptive.cost.particle_steps;
      if (ratio > max_ratio) {
        std::cerr << "grid step " << g.step << " x " << g.seeds << " seeds x T " << g.t_max << ": not run, costs about "
                  << ratio << "x the adaptive campaign, past --max-ratio " << max_ratio << " (" << e.particle_steps
                  << " particle-steps: " << e.measured << " runs measured, " << e.estimated << " estimated)\n";
        ++c.too_costly;
        continue;
      }
    }
    const std::set<double> phis(gs.phi.begin(), gs.phi.end());
    const WriterLock lock(gdb);
    Catalog db(gdb, Catalog::Access::read_write);
    run_campaign(gs, db, o);
    const Result r = evaluate(db, [&](const RunRecord& x) { return phis.count(x.phi) && x.seed <= g.seeds; });
    const std::string short_of = shortfall(r, c.adaptive, target);
    const bool as_good = short_of.empty();
    std::cerr << "grid step " << g.step << " x " << g.seeds << " seeds x T " << g.t_max << ": " << r.cost.runs << " runs, "
              << r.cost.particle_steps << " particle-steps, " << (as_good ? "as good" : "not yet: " + short_of) << "\n";
    if (every_grid) c.grids.emplace_back(g, r);
    if (!c.winner) {
      c.grid = r;
      if (as_good) c.winner = g;
    }
    if (c.winner && !every_grid) break;
    if (r.cost.particle_steps > max_ratio * c.adaptive.cost.particle_steps) break;  // a lower bound is enough
  }
  return c;
}

// How close a campaign design's lines come to the truth over the universes:
// per line, in how many it is located and the rms and mean of (phi_c -
// truth) over those; and its mean cost.
struct TrueError {
  std::map<Line, int> located;
  std::map<Line, double> rms, bias;
  double particle_steps = 0;
};

double truth_of(const jamfarm::testing::SyntheticLines& lines, Line l) {
  return l == Line::J1 ? lines.j1 : l == Line::J2 ? lines.j2 : lines.j3;
}

TrueError true_error(const std::vector<Result>& per_universe, const std::vector<jamfarm::testing::SyntheticLines>& truth) {
  TrueError e;
  for (Line l : kLines) {
    double sum = 0, sum_signed = 0;
    int n = 0;
    for (std::size_t u = 0; u < per_universe.size(); ++u) {
      const LineFit& f = per_universe[u].lines.fit(l);
      if (!f.ok) continue;
      const double t = truth_of(truth[u], l);
      sum += (f.phi_c - t) * (f.phi_c - t);
      sum_signed += f.phi_c - t;
      ++n;
    }
    e.located[l] = n;
    e.rms[l] = n ? std::sqrt(sum / n) : 0;
    e.bias[l] = n ? sum_signed / n : 0;
  }
  for (const Result& r : per_universe) e.particle_steps += r.cost.particle_steps / per_universe.size();
  return e;
}

// At least as precise as the adaptive campaign on every targeted line:
// located in at least `share` of the universes where it located it (1: as
// often; the adaptive campaign runs until its lines are located, a grid is
// fixed in advance), and an rms error no larger (below the 1e-4 phi grid,
// errors are equal).
bool as_precise(const TrueError& grid, const TrueError& adaptive, const AdaptiveTarget& target, double share) {
  for (Line l : kLines) {
    if (!target.wants(l)) continue;
    if (grid.located.at(l) < std::ceil(share * adaptive.located.at(l) - 1e-9)) return false;
    if (std::max(grid.rms.at(l), 1e-4) > std::max(adaptive.rms.at(l), 1e-4) * (1 + 1e-9)) return false;
  }
  return true;
}

void print_true_errors(const AdaptiveTarget& target, const TrueError& adaptive,
                       const std::vector<std::pair<Grid, TrueError>>& designs, int universes) {
  std::printf("\n### By the lines' true error over %d universes (the lines drawn off the phi grids)\n\n", universes);
  print_header(target, {"campaign", "mean particle-steps", "/ adaptive"}, " located, rms error (mean)");
  auto row = [&](const std::string& name, const TrueError& e) {
    std::printf("\n| %s | %.3g | %.2f |", name.c_str(), e.particle_steps, e.particle_steps / adaptive.particle_steps);
    for (Line l : kLines)
      if (target.wants(l)) std::printf(" %d, %.4f (%+.4f) |", e.located.at(l), e.rms.at(l), e.bias.at(l));
  };
  row("adaptive", adaptive);
  const std::pair<Grid, TrueError>*winner = nullptr, *winner_90 = nullptr;
  for (const auto& d : designs) {
    char name[128];
    const bool good = as_precise(d.second, adaptive, target, 1.0);
    const bool good_90 = as_precise(d.second, adaptive, target, 0.9);
    std::snprintf(name, sizeof name, "grid, step %g, %d seeds, T_max %g%s", d.first.step, d.first.seeds, d.first.t_max,
                  good ? " (as precise)" : good_90 ? " (as precise where located, 90%)" : "");
    row(name, d.second);
    if (good && !winner) winner = &d;
    if (good_90 && !winner_90) winner_90 = &d;
  }
  std::printf("\n\n");
  for (const auto& [w, what] : {std::pair{winner, "located as often"}, {winner_90, "located in 90% as often"}}) {
    if (w)
      std::printf("mean particle-steps, cheapest grid as precise (%s) / adaptive: %.2f\n", what,
                  w->second.particle_steps / adaptive.particle_steps);
    else
      std::printf("no grid run in every universe is as precise (%s): the ratio is above the costliest row's\n", what);
  }
}

int run(int argc, char** argv) {
  if (argc < 3) {
    std::cerr << "usage: jamfarm_adaptive_vs_grid SPEC OUTDIR [--synthetic [--universes K [--first-universe F]] [--true-error]] [--threads N] [--max-ratio R] [--grid STEPxSEEDSxT ...]\n";
    return 2;
  }
  const std::string spec_file = argv[1], out = argv[2];
  bool synthetic = false, by_true_error = false;
  int threads = 0, universes = 1, first_universe = 0;
  double max_ratio = 8;
  std::vector<Grid> picked;
  for (int k = 3; k < argc; ++k) {
    if (!std::strcmp(argv[k], "--synthetic")) synthetic = true;
    if (!std::strcmp(argv[k], "--threads") && k + 1 < argc) threads = std::atoi(argv[++k]);
    if (!std::strcmp(argv[k], "--max-ratio") && k + 1 < argc) max_ratio = std::atof(argv[++k]);
    if (!std::strcmp(argv[k], "--universes") && k + 1 < argc) universes = std::max(1, std::atoi(argv[++k]));
    if (!std::strcmp(argv[k], "--first-universe") && k + 1 < argc) first_universe = std::max(0, std::atoi(argv[++k]));
    if (!std::strcmp(argv[k], "--true-error")) by_true_error = true;
    if (!std::strcmp(argv[k], "--grid") && k + 1 < argc) {
      Grid g{0, 0, 0, 0};
      if (std::sscanf(argv[++k], "%lfx%dx%lf", &g.step, &g.seeds, &g.t_max) != 3) {
        std::cerr << "--grid " << argv[k] << ": expected STEPxSEEDSxT, e.g. 0.003x8x60\n";
        return 2;
      }
      picked.push_back(g);
    }
  }
  if (by_true_error && !synthetic) {
    std::cerr << "--true-error needs the synthetic engine's known lines: it needs --synthetic\n";
    return 2;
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
  const std::vector<Grid> candidates = candidate_grids(spec);
  for (const Grid& p : picked)
    if (std::none_of(candidates.begin(), candidates.end(), [&](const Grid& g) { return g.is(p); })) {
      std::cerr << "--grid " << p.step << "x" << p.seeds << "x" << p.t_max << ": not one of the spec's candidate grids:";
      for (const Grid& g : candidates) std::cerr << " " << g.step << "x" << g.seeds << "x" << g.t_max;
      std::cerr << "\n";
      return 2;
    }
  const AdaptiveTarget& target = spec.adaptive->targets.front();
  std::vector<double> ratios;
  int lower_bounds = 0;
  // How far each campaign's lines fall from the synthetic truth, in errors.
  std::map<std::string, std::vector<double>> pulls;
  // --true-error: each universe's adaptive result and every grid's, by design.
  std::vector<jamfarm::testing::SyntheticLines> truths;
  std::vector<Result> adaptive_results;
  std::map<std::tuple<double, int, double>, std::pair<Grid, std::vector<Result>>> grid_results;
  for (int u = 0; u < universes; ++u) {
    jamfarm::testing::SyntheticLines lines;
    lines.universe = static_cast<std::uint64_t>(first_universe + u);
    if (by_true_error) {
      // Lines off every grid: on a grid point, a bracket sits on the truth
      // (the default lines 0.600, 0.620, 0.640 are points of every grid and
      // of the adaptive spec's first round).
      Random shift(mix_seed(0x7a11e5, lines.universe));
      lines.j1 += shift.uniform(-0.0015, 0.0015);
      lines.j2 += shift.uniform(-0.0015, 0.0015);
      lines.j3 += shift.uniform(-0.0015, 0.0015);
    }
    truths.push_back(lines);
    jamfarm::testing::SyntheticExecutor fake(lines);
    FarmOptions o;
    o.code_version = "bench";
    o.threads = threads;
    o.progress = !synthetic;
    if (synthetic) o.executor = &fake;
    const std::string dir = universes > 1 ? out + "/universe-" + std::to_string(lines.universe) : out;
    if (universes > 1) std::printf("### universe %d\n\n", static_cast<int>(lines.universe));
    const Comparison c = compare(spec, spec_file, dir, o, max_ratio, by_true_error, picked);
    print_table(target, c.adaptive, c.grid, c.winner, picked.empty(), c.skipped, c.too_costly, max_ratio);
    if (by_true_error) std::printf("\ntruth: phi_J1 %.4f, phi_J2 %.4f, phi_J3 %.4f\n", lines.j1, lines.j2, lines.j3);
    adaptive_results.push_back(c.adaptive);
    for (const auto& [g, r] : c.grids) {
      auto& slot = grid_results[{g.step, g.seeds, g.t_max}];
      slot.first = g;
      slot.second.push_back(r);
    }
    ratios.push_back(c.ratio());
    lower_bounds += !c.winner;
    for (Line l : kLines) {
      if (!target.wants(l)) continue;
      const double truth = truth_of(lines, l);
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
  if (by_true_error) {
    // Only designs run in every universe (a grid past max_ratio x one
    // universe's adaptive cost is not run there), cheapest first.
    std::vector<std::pair<Grid, TrueError>> designs;
    for (const auto& [key, slot] : grid_results)
      if (static_cast<int>(slot.second.size()) == universes) designs.emplace_back(slot.first, true_error(slot.second, truths));
    std::stable_sort(designs.begin(), designs.end(),
                     [](const auto& x, const auto& y) { return x.second.particle_steps < y.second.particle_steps; });
    print_true_errors(target, true_error(adaptive_results, truths), designs, universes);
  }
  return 0;
}

}  // namespace

// A refused lock, a bad spec or a failed catalog write: said, not a terminate.
int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "jamfarm_adaptive_vs_grid: " << e.what() << "\n";
    return 1;
  }
}
