// Adaptive campaigns on a stand-in engine with known lines: the loop finds
// them to its stated precision, deterministically, through stops and
// resumes; a budget that runs out is reported as such.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "aggregator/lines.hpp"
#include "aggregator/runs.hpp"
#include "farm_fixtures.hpp"
#include "scheduler/adaptive.hpp"
#include "scheduler/farm.hpp"
#include "synthetic_executor.hpp"
#include "synthetic_flows.hpp"

namespace jamfarm {
namespace {

using nlohmann::json;
using testing::SyntheticExecutor;
using testing::SyntheticLines;

json adaptive_spec() {
  return json::parse(R"({
    "name": "adaptive-synthetic", "geometry": {"lx": 5, "ly": 5, "lz": 3},
    "phi_calibration": {"mode": "nominal"},
    "protocols": {"creep": {"T_max": 30, "watch_for_jam": true}, "cycle": {}},
    "axes": {"sigma": [2e-3], "mu": [0.1]},
    "adaptive": {"lines": ["J1", "J2", "J3"], "precision": 0.003, "phi": {"from": 0.56, "to": 0.68},
                 "initial_points": 7, "seeds": {"min": 4, "max": 48}, "round_tasks": 48, "max_rounds": 20}
  })");
}

struct Outcome {
  FarmReport report;
  std::vector<TaskRecord> tasks;
  std::vector<RoundTask> rounds;
};

Outcome run_adaptive(const json& j, const std::string& db, int threads, const std::atomic<bool>* stop = nullptr,
                 std::function<void(int)> after = {}, SyntheticLines truth = {}) {
  SyntheticExecutor exec(truth);
  Catalog c(db, Catalog::Access::read_write);
  FarmOptions o;
  o.code_version = "test";
  o.executor = &exec;
  o.threads = threads;
  o.bootstrap = 60;
  o.stop = stop;
  o.after_task = std::move(after);
  Outcome r;
  r.report = run_campaign(parse_campaign(j, "spec"), c, o);
  r.tasks = c.tasks();
  r.rounds = c.round_tasks();
  return r;
}

const LineStatus& line(const FarmReport& r, Line l) {
  for (const auto& s : r.lines)
    if (s.line == l) return s;
  throw std::runtime_error("line not reported");
}

// The campaign converged, every line to 0.003 and within three of its error
// bars of the truth.
void expect_lines_found(const Outcome& r, const SyntheticLines& truth) {
  EXPECT_NE(r.report.adaptive_stop.find("converged"), std::string::npos) << r.report.adaptive_stop;
  for (auto [l, value] : {std::pair{Line::J1, truth.j1}, std::pair{Line::J2, truth.j2}, std::pair{Line::J3, truth.j3}}) {
    const LineStatus& s = line(r.report, l);
    ASSERT_TRUE(s.ok) << line_name(l) << ": " << s.note;
    EXPECT_LE(s.error, 0.003) << line_name(l);
    EXPECT_DOUBLE_EQ(s.error, std::max(s.error_below, s.error_above)) << line_name(l);
    EXPECT_NEAR(s.phi_c, value, 3 * std::max(s.error, 1e-3)) << line_name(l) << " +- " << s.error;
  }
}

// What status and resume print: both sides of an asymmetric bar (phi_J1's),
// +- for a symmetric one.
TEST(Adaptive, ALinesEstimateSaysBothSidesOfItsBar) {
  LineStatus s;
  s.ok = true;
  s.phi_c = 0.6381;
  s.error = 0.0051;
  s.error_below = 0.0051;
  s.error_above = 0.0003;
  EXPECT_EQ(s.estimate(), "0.6381 -0.0051 +0.0003");
  s.error_above = 0.0051;
  EXPECT_EQ(s.estimate(), "0.6381 +- 0.0051");
}

TEST(Adaptive, FindsKnownLinesToItsPrecision) {
  const std::string db = testing::temp_db("adaptive_known");
  const Outcome r = run_adaptive(adaptive_spec(), db, 2);
  expect_lines_found(r, SyntheticLines{});
  EXPECT_GE(r.report.rounds, 1);
  // Every task after the first round carries its round and reason.
  int later = 0;
  for (const auto& t : r.rounds) {
    EXPECT_FALSE(t.reason.empty());
    later += t.round > 0;
  }
  EXPECT_GT(later, 0);
  EXPECT_EQ(r.rounds.size(), r.tasks.size());
}

TEST(Adaptive, OneAndTwoThreadsAndAStoppedThenResumedRunGiveTheSameCatalog) {
  const Outcome one = run_adaptive(adaptive_spec(), testing::temp_db("adaptive_one"), 1);
  const Outcome two = run_adaptive(adaptive_spec(), testing::temp_db("adaptive_two"), 2);
  // Stopped in the middle of a later round, then resumed (twice).
  const std::string db = testing::temp_db("adaptive_stopped");
  std::atomic<bool> stop{false};
  const std::size_t grid = 7 * 4 * 2;
  const Outcome first = run_adaptive(adaptive_spec(), db, 2, &stop, [&](int n) {
    if (n >= static_cast<int>(grid) + 10) stop = true;
  });
  EXPECT_TRUE(first.report.stopped);
  stop = false;
  const Outcome second = run_adaptive(adaptive_spec(), db, 1, &stop, [&](int n) {
    if (n >= 25) stop = true;
  });
  stop = false;
  const Outcome resumed = run_adaptive(adaptive_spec(), db, 2);
  for (const Outcome* r : {&two, &resumed}) {
    ASSERT_EQ(r->tasks.size(), one.tasks.size());
    for (std::size_t k = 0; k < one.tasks.size(); ++k) {
      EXPECT_EQ(r->tasks[k].hash, one.tasks[k].hash) << k;
      EXPECT_EQ(r->tasks[k].status, one.tasks[k].status) << k;
    }
    ASSERT_EQ(r->rounds.size(), one.rounds.size());
    for (std::size_t k = 0; k < one.rounds.size(); ++k) {
      EXPECT_EQ(r->rounds[k].round, one.rounds[k].round);
      EXPECT_EQ(r->rounds[k].reason, one.rounds[k].reason);
    }
    EXPECT_EQ(r->report.adaptive_stop, one.report.adaptive_stop);
  }
}

// With the modulus protocol: no modulus run on the initial grid, seeds.min
// of them at every point whose creep runs jam, none where the packing flows,
// and the campaign converges only when those are run too.
TEST(Adaptive, ModulusRunsGoWhereThePackingJams) {
  json j = adaptive_spec();
  j["protocols"]["modulus"] = json::object();
  const Outcome r = run_adaptive(j, testing::temp_db("adaptive_modulus"), 2);
  EXPECT_NE(r.report.adaptive_stop.find("every jammed point has its modulus runs"), std::string::npos)
      << r.report.adaptive_stop;
  std::map<double, int> moduli;
  std::map<std::int64_t, int> round_of;
  for (const auto& t : r.rounds) round_of[t.task] = t.round;
  const SyntheticLines truth;
  for (const auto& t : r.tasks)
    if (t.protocol == "modulus") {
      ++moduli[t.phi];
      EXPECT_GT(round_of.at(t.id), 0) << "a modulus run on the initial grid, phi " << t.phi;
      EXPECT_GE(t.phi, truth.j2) << "a modulus run where the packing flows";
    }
  ASSERT_FALSE(moduli.empty());
  for (auto [phi, n] : moduli) EXPECT_EQ(n, 4) << phi;  // seeds.min
  // Every point above phi_J2 (where every creep run jams) has them.
  std::set<double> jammed;
  for (const auto& t : r.tasks)
    if (t.protocol == "creep" && t.phi >= truth.j2) jammed.insert(t.phi);
  for (double phi : jammed) EXPECT_TRUE(moduli.count(phi)) << "no modulus runs at jammed phi " << phi;
}

// phi_J2 above the range: every run flows at its top. No seeds are piled
// there to refine an extrapolation: the campaign ends with what the first
// runs give (met or not), its estimate above the range.
TEST(Adaptive, ALineAboveTheRangeGetsNoMoreRunsAtItsTop) {
  json j = adaptive_spec();
  j["adaptive"]["lines"] = {"J2"};
  j["adaptive"]["precision"] = 0.0005;
  j["adaptive"]["phi"]["to"] = 0.60;  // the synthetic phi_J2 is 0.62
  j["protocols"].erase("cycle");
  const Outcome r = run_adaptive(j, testing::temp_db("adaptive_above"), 2);
  int at_top = 0;
  for (const auto& t : r.tasks) at_top += t.phi > 0.5999;
  EXPECT_EQ(at_top, 4) << "seeds.min at the top of the range, no more";
  EXPECT_NE(r.report.adaptive_stop.find("stalled"), std::string::npos) << r.report.adaptive_stop;
  const LineStatus& j2 = line(r.report, Line::J2);
  EXPECT_GT(j2.phi_c, 0.60) << j2.note;
}

// Packings from phi 0.635 up cannot be prepared, below the synthetic
// phi_J3 (0.64), where Delta L has not vanished: those tasks fail with their
// reason, and once a phi has failed no later round proposes runs at or above
// it (the J3 rule would look ever higher). phi_J1 and phi_J2 are still
// located; the campaign stalls and says where the packings end.
TEST(Adaptive, NoRunsAreProposedWherePackingsCannotBePrepared) {
  SyntheticLines truth;
  truth.unpackable_from = 0.635;
  const Outcome r = run_adaptive(adaptive_spec(), testing::temp_db("adaptive_unpackable"), 2, nullptr, {}, truth);
  std::map<std::int64_t, int> round_of;
  for (const auto& t : r.rounds) round_of[t.task] = t.round;
  int failed = 0, after_failure = 0;
  double lowest = 1;  // the lowest phi that failed in the rounds so far
  for (int round = 0; round <= r.report.rounds + 1; ++round) {
    for (const auto& t : r.tasks) {
      if (round_of.at(t.id) != round) continue;
      after_failure += t.phi >= lowest;
      if (t.status != "failed") continue;
      ++failed;
      EXPECT_GE(t.phi, truth.unpackable_from);
      EXPECT_NE(t.error.find("the packing cannot be prepared: preparation: the grains do not fit"), std::string::npos)
          << t.error;
    }
    for (const auto& t : r.tasks)
      if (round_of.at(t.id) == round && t.status == "failed") lowest = std::min(lowest, t.phi);
  }
  EXPECT_GT(failed, 0) << "the initial grid reaches 0.68";
  EXPECT_EQ(after_failure, 0) << "runs proposed at or above a phi that could not be packed";
  EXPECT_NE(r.report.adaptive_stop.find("stalled"), std::string::npos) << r.report.adaptive_stop;
  EXPECT_NE(r.report.adaptive_stop.find("a packing there could not be prepared"), std::string::npos)
      << r.report.adaptive_stop;
  EXPECT_TRUE(line(r.report, Line::J1).met());
  EXPECT_TRUE(line(r.report, Line::J2).met());
  EXPECT_FALSE(line(r.report, Line::J3).met());
}

// Only grains that do not fit mark a phi unpackable for the planner; a
// packing still moving after its relaxation, or another error, fails its task
// only. (The texts are those of the paper campaign's catalog: its one
// restless packing at 0.6419 (round 8) had cut the range to 0.6418 in rounds 9 - 14.)
TEST(Adaptive, OnlyGrainsThatDoNotFitMakeAPhiUnpackable) {
  TaskRecord t;
  t.status = "failed";
  t.error = unpackable_failure(
      "preparation: 2562 grains do not fit in the 16 x 16 x 8 gap (nominal phi 0.65501): the relaxed packing is "
      "compressed to overlaps of 0.0517599 D (> 0.05)");
  EXPECT_TRUE(failed_unpackable(t));
  t.error = unpackable_failure(
      "preparation: the packing of 2418 grains (phi 0.618194) still moves after 60 tau of relaxation (K_t per grain "
      "1.93254e-07)");
  EXPECT_FALSE(failed_unpackable(t));
  t.error = unpackable_failure("engine: a grain left the gap");
  EXPECT_FALSE(failed_unpackable(t));
  t.error = "engine: grains do not fit";  // not a packing's failure
  EXPECT_FALSE(failed_unpackable(t));
}

// A tenth of the packings, at every phi, still move after their relaxation:
// those tasks fail with their reason, the range is not cut short at the
// lowest of them, and the lines are found as without them.
TEST(Adaptive, APackingThatStillMovesFailsItsTaskNotItsPhi) {
  SyntheticLines truth;
  truth.restless_fraction = 0.1;
  const Outcome r = run_adaptive(adaptive_spec(), testing::temp_db("adaptive_restless"), 2, nullptr, {}, truth);
  int failed = 0;
  double lowest_failed = 1, highest_run = 0;
  for (const auto& t : r.tasks) {
    if (t.status == "failed") {
      ++failed;
      lowest_failed = std::min(lowest_failed, t.phi);
      EXPECT_NE(t.error.find("still moves"), std::string::npos) << t.error;
    }
    highest_run = std::max(highest_run, t.phi);
  }
  ASSERT_GT(failed, 0);
  EXPECT_LT(lowest_failed, 0.62) << "a restless packing below the top of the range";
  EXPECT_GT(highest_run, 0.679) << "runs still proposed at the top of the range";
  EXPECT_EQ(r.report.adaptive_stop.find("could not be prepared"), std::string::npos) << r.report.adaptive_stop;
  expect_lines_found(r, truth);
}

// A quarter of the packings below phi_J2 hold (slip and jam within ~1 tau
// without flowing), also below phi_J1: t_jam counts the flows only, so the
// lines are found as without them.
TEST(Adaptive, PackingsThatHoldWithoutFlowingAreNotJamsOfTheFlows) {
  SyntheticLines truth;
  truth.held_fraction = 0.25;
  const Outcome r = run_adaptive(adaptive_spec(), testing::temp_db("adaptive_held"), 2, nullptr, {}, truth);
  // (creep runs below phi_J1, where a held packing would pass for a jam)
  int creep_below_j1 = 0;
  for (const auto& t : r.tasks) creep_below_j1 += t.protocol == "creep" && t.phi < truth.j1;
  ASSERT_GT(creep_below_j1, 8);
  expect_lines_found(r, truth);
}

// Delta L falls exponentially at every phi that packs (the paper box at
// sigma 2e-3): no vanishing, no crossover. phi_J3 is reported not located,
// with why, never as a line; phi_J2 is still found, and the campaign ends.
TEST(Adaptive, ADeltaLThatOnlyFallsExponentiallyGivesNoPhiJ3) {
  SyntheticLines truth;
  truth.slip_decay = 0.012;      // Delta L 2 D at phi_J2, 0.013 D at 0.68 (above the 0.01 D tolerance)
  truth.j3 = 1.0;                // every jam a slip and jam, none elastic
  truth.unpackable_from = 0.681;
  json j = adaptive_spec();
  j["adaptive"]["lines"] = {"J2", "J3"};
  const Outcome r = run_adaptive(j, testing::temp_db("adaptive_exponential"), 2, nullptr, {}, truth);
  const LineStatus& j3 = line(r.report, Line::J3);
  EXPECT_FALSE(j3.ok) << j3.phi_c;
  EXPECT_NE(j3.note.find("falls exponentially"), std::string::npos) << j3.note;
  EXPECT_TRUE(line(r.report, Line::J2).met());
  EXPECT_EQ(r.report.adaptive_stop.find("converged"), std::string::npos) << r.report.adaptive_stop;
  int cycles = 0;
  for (const auto& t : r.tasks) cycles += t.protocol == "cycle";
  EXPECT_LT(cycles, 120) << "no endless cycles for a line the data cannot give";
}

TEST(Adaptive, ABudgetThatRunsOutIsReportedNotALine) {
  json j = adaptive_spec();
  j["adaptive"]["budget"] = {{"tasks", 80}};
  const Outcome r = run_adaptive(j, testing::temp_db("adaptive_budget"), 2);
  EXPECT_NE(r.report.adaptive_stop.find("task cap"), std::string::npos) << r.report.adaptive_stop;
  EXPECT_LE(r.tasks.size(), 80u);
  // What was not reached says so: not located, or an error above the target.
  int unmet = 0;
  for (const auto& s : r.report.lines) unmet += !s.met();
  EXPECT_GT(unmet, 0);
}

TEST(Adaptive, InputErrorsNameTheField) {
  auto error_of = [](const json& j) {
    try {
      parse_campaign(j, "spec.json");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  json j = adaptive_spec();
  j["adaptive"]["lines"] = {"J4"};
  EXPECT_NE(error_of(j).find("$.adaptive.lines[0]"), std::string::npos) << error_of(j);
  j = adaptive_spec();
  j["adaptive"].erase("phi");
  EXPECT_NE(error_of(j).find("$.adaptive: missing \"phi\""), std::string::npos) << error_of(j);
  j = adaptive_spec();
  j["protocols"]["creep"]["watch_for_jam"] = false;
  EXPECT_NE(error_of(j).find("$.protocols.creep.watch_for_jam"), std::string::npos) << error_of(j);
  j = adaptive_spec();
  j["protocols"].erase("cycle");
  EXPECT_NE(error_of(j).find("phi_J3 needs the cycle protocol"), std::string::npos) << error_of(j);
  j = adaptive_spec();
  j["adaptive"]["precision"] = {{"J5", 0.01}};
  EXPECT_NE(error_of(j).find("$.adaptive.precision"), std::string::npos) << error_of(j);
  j = adaptive_spec();
  j["adaptive"]["seeds"] = {{"min", 8}, {"max", 4}};
  EXPECT_NE(error_of(j).find("$.adaptive.seeds.max"), std::string::npos) << error_of(j);
  j = adaptive_spec();
  j["adaptive"]["targets"] = {{{"sigma", 1e-3}, {"mu", 0.1}, {"lines", {"J2"}}}};
  EXPECT_NE(error_of(j).find("is not a point of the axes"), std::string::npos) << error_of(j);
  j = adaptive_spec();
  j["axes"]["phi"] = {0.61234};
  EXPECT_NE(error_of(j).find("grid"), std::string::npos) << error_of(j);
  // A valid one: its first round is the section's grid.
  const CampaignSpec s = parse_campaign(adaptive_spec(), "spec.json");
  EXPECT_EQ(s.phi.size(), 7u);
  EXPECT_EQ(s.phi.front(), 0.56);
  EXPECT_EQ(s.phi.back(), 0.68);
  EXPECT_EQ(s.seeds.size(), 4u);
}

// Stress cycles (a cycle-only campaign: every point counts for Delta L),
// four seeds a phi with the given mean Delta L and 10% scatter.
std::vector<RunRecord> cycles_with_slip(const std::vector<std::pair<double, double>>& phi_slip) {
  std::vector<RunRecord> runs;
  for (const auto& [phi, slip] : phi_slip)
    for (long seed = 1; seed <= 4; ++seed) {
      RunRecord r = testing::synthetic_run("cycle", phi, seed);
      r.regime = "none";
      r.slip = slip * (1 + 0.1 * (static_cast<double>(seed) - 2.5));
      runs.push_back(r);
    }
  return runs;
}

std::vector<PlacedTask> placed_of(const std::vector<RunRecord>& runs) {
  std::vector<PlacedTask> placed;
  for (const auto& r : runs) placed.push_back({r.phi, r.sigma, r.mu, r.protocol, r.seed, false, true});
  return placed;
}

// One cycle's Delta L near zero below every slipping phi (the demo's 0.61) is
// the seeds' scatter, not the line: the bracket is where it vanishes above them.
TEST(Adaptive, PhiJ3IsBracketedAboveTheSlippingPhiNotBelowThem) {
  json j = adaptive_spec();
  j["adaptive"]["lines"] = {"J3"};
  const CampaignSpec spec = parse_campaign(j, "spec.json");
  const auto runs = cycles_with_slip(
      {{0.61, 0.001}, {0.62, 1.0}, {0.625, 0.7}, {0.63, 0.3}, {0.635, 0.2}, {0.645, 0.004}, {0.66, 0.002}});
  const RoundPlan plan = propose_round(spec, 1, runs, placed_of(runs), Spent{}, 60);
  bool bracketed = false;
  for (const Proposal& p : plan.proposals)
    if (p.reason.find("bracket where Delta L vanishes") != std::string::npos) {
      bracketed = true;
      EXPECT_GT(p.phi, 0.635);
      EXPECT_LT(p.phi, 0.645);
    }
  std::string proposed;
  for (const Proposal& p : plan.proposals) proposed += "\n" + std::to_string(p.phi) + " " + p.protocol + ": " + p.reason;
  EXPECT_TRUE(bracketed) << "no bracket above the highest slipping phi; proposed:" << proposed << "\n" << plan.stop_text;
}

// The jammed packings' pressure turns up at 0.664 with only 0.67 and 0.68
// above it (the paper box after round 17): the next round puts creep runs
// across the break (0.665, where only cycles ran) and above it (0.675),
// each phi's creep runs ahead of its cycles, and status shows the cusp.
TEST(Adaptive, APressureCuspWithTooFewPhiAboveGetsCreepRunsAcrossAndAboveIt) {
  json j = adaptive_spec();
  j["adaptive"]["lines"] = {"J3"};
  const CampaignSpec spec = parse_campaign(j, "spec.json");
  Random rng(5);
  std::vector<RunRecord> runs =
      testing::jammed_with_pressure_cusp({0.64, 0.645, 0.65, 0.655, 0.66, 0.67, 0.68}, 4, 0.664, 0.005, rng);
  for (const auto& [phi, slip] : std::vector<std::pair<double, double>>{
           {0.64, 2.0}, {0.645, 1.2}, {0.65, 0.8}, {0.655, 0.5}, {0.66, 0.2}, {0.665, 0.1}, {0.67, 0.05}, {0.68, 0.02}})
    for (long seed = 1; seed <= 4; ++seed) {
      RunRecord r = testing::synthetic_run("cycle", phi, seed);
      r.regime = "none";
      r.slip = slip * (1 + 0.05 * (static_cast<double>(seed) - 2.5));
      runs.push_back(r);
    }
  const RoundPlan plan = propose_round(spec, 1, runs, placed_of(runs), Spent{}, 60);
  const LineStatus& j3 = plan.lines.at(0);
  EXPECT_NE(j3.pressure_cusp.find("the pressure turns up at 0.66"), std::string::npos) << j3.pressure_cusp;
  std::map<std::pair<double, std::string>, int> cusp_runs;  // (phi, protocol) -> runs, in order of proposal
  std::vector<std::pair<double, std::string>> order;
  std::string proposed;
  for (const Proposal& p : plan.proposals) {
    proposed += "\n" + std::to_string(p.phi) + " " + p.protocol + ": " + p.reason;
    if (p.reason.rfind("J3: the pressure's cusp at", 0) != 0) continue;
    if (!cusp_runs[{p.phi, p.protocol}]++) order.push_back({p.phi, p.protocol});
  }
  EXPECT_EQ((cusp_runs[{0.665, "creep"}]), 4) << proposed;
  EXPECT_EQ((cusp_runs[{0.665, "cycle"}]), 0) << proposed;  // it has its cycles
  EXPECT_EQ((cusp_runs[{0.675, "creep"}]), 4) << proposed;
  EXPECT_EQ((cusp_runs[{0.675, "cycle"}]), 4) << proposed;
  const auto at = [&](double phi, const char* protocol) {
    return std::find(order.begin(), order.end(), std::pair<double, std::string>(phi, protocol)) - order.begin();
  };
  EXPECT_LT(at(0.675, "creep"), at(0.675, "cycle")) << proposed;
}

// An unstable cusp (the data show the break, fewer than half the bootstrap's
// replicas do): the jammed creep runs of the 8 x 8 x 8 stress campaign at
// 1e-3, as measured (their P, kn/D, by phi and seed; those that flowed,
// then jammed, among them), whose break at 0.6552 42 of 200 replicas saw.
// The next round gives seeds.min more creep runs to the last phi before the
// break and to the first three on its rise.
TEST(Adaptive, AnUnstablePressureCuspGetsSeedsEitherSideOfItsBreak) {
  json j = adaptive_spec();
  j["adaptive"]["lines"] = {"J3"};
  j["adaptive"]["round_tasks"] = 500;  // every proposal, uncut
  const CampaignSpec spec = parse_campaign(j, "spec.json");
  const std::vector<std::pair<double, std::vector<double>>> measured{
      {0.6194, {0.00437}}, {0.6201, {0.00393}}, {0.6208, {0.00403}}, {0.6222, {0.00462}},
      {0.625, {0.00473, 0.00416}}, {0.6266, {0.00429, 0.00422}}, {0.6294, {0.00438, 0.00397}},
      {0.6322, {0.00430, 0.00419, 0.00426, 0.00421}}, {0.635, {0.00428, 0.00478, 0.00373, 0.00407}},
      {0.6377, {0.00436, 0.00376}},                   {0.6419, {0.00382, 0.00404}},
      {0.6475, {0.00365, 0.00412, 0.00374, 0.00365}}, {0.6531, {0.00324, 0.00370}},
      {0.6559, {0.00360, 0.00354}},                   {0.6587, {0.00660, 0.00350, 0.00512}},
      {0.67, {0.00696, 0.00973, 0.00838, 0.00426}}};
  std::vector<RunRecord> runs;
  for (const auto& [phi, P] : measured)
    for (std::size_t k = 0; k < P.size(); ++k) {
      RunRecord r = testing::synthetic_run("creep", phi, static_cast<long>(k) + 1);
      r.regime = "slip_then_jam";
      r.t_jam = 5.0;
      r.Z = 6.0;
      r.P = P[k];
      runs.push_back(r);
    }
  const RoundPlan plan = propose_round(spec, 1, runs, placed_of(runs), Spent{}, 200);
  const LineStatus& j3 = plan.lines.at(0);
  ASSERT_NE(j3.pressure_cusp.find("unstable"), std::string::npos) << j3.pressure_cusp;
  std::map<double, int> seeds;  // phi -> creep runs placed for the unstable break
  std::string proposed;
  for (const Proposal& p : plan.proposals) {
    proposed += "\n" + std::to_string(p.phi) + " " + p.protocol + ": " + p.reason;
    if (p.protocol == "creep" && p.reason.find("more seeds either side of the break") != std::string::npos) ++seeds[p.phi];
  }
  EXPECT_EQ(seeds.size(), 4u) << proposed;
  for (double phi : {0.6531, 0.6559, 0.6587, 0.67}) EXPECT_EQ(seeds[phi], 4) << phi << proposed;
}

// A steady flow watched 30 tau whose eta diverges at 0.64 (2% apart between seeds).
RunRecord steady_flow(double phi, long seed) {
  RunRecord r = testing::synthetic_run("creep", phi, seed);
  r.regime = "flow";
  r.censored = true;
  r.t_end = 30;
  r.eta = 1e-4 * std::pow(0.64 - phi, -0.75) * (1 + 0.02 * (static_cast<double>(seed) - 2.5));
  r.v_s = r.sigma * 3 / *r.eta;
  return r;
}
// A packing at 0.632 that slips and jams without flowing.
RunRecord stuck_at_0632(long seed) {
  RunRecord r = testing::synthetic_run("creep", 0.632, seed);
  r.regime = "slip_then_jam";
  r.t_jam = 2;
  return r;
}

// Four steady flows at each of 0.60 - 0.63, and `stuck` packings at 0.632.
std::vector<RunRecord> runs_with_stuck(int stuck) {
  std::vector<RunRecord> runs;
  for (double phi : {0.60, 0.61, 0.62, 0.625, 0.63})
    for (long seed = 1; seed <= 4; ++seed) runs.push_back(steady_flow(phi, seed));
  for (long seed = 1; seed <= stuck; ++seed) runs.push_back(stuck_at_0632(seed));
  return runs;
}

// Steady flows up to 0.63 whose eta diverges at 0.64, and at 0.632 runs
// that slip and jam: phi_J2 is held at the bracket 0.63 - 0.632 to +-0.001,
// within the target. On two runs at 0.632 that end is not yet held: the
// line is unmet and the next round tops 0.632 up to seeds.min; on four it is.
TEST(Adaptive, PhiJ2HeldAtABracketNeedsSeedsMinRunsAtItsEnd) {
  json j = adaptive_spec();
  j["adaptive"]["lines"] = {"J2"};
  const CampaignSpec spec = parse_campaign(j, "spec.json");
  const auto two = runs_with_stuck(2);
  const PhaseLines lines = fit_lines(two);
  ASSERT_TRUE(lines.j2.ok) << lines.j2.reason;
  ASSERT_EQ(lines.j2.method, FitMethod::power_law_at_bracket);
  ASSERT_LE(lines.j2.phi_c_err, 0.003);
  const RoundPlan plan = propose_round(spec, 1, two, placed_of(two), Spent{}, 60);
  const LineStatus& j2 = plan.lines.at(0);
  EXPECT_FALSE(j2.confirmed);
  EXPECT_FALSE(j2.met());
  EXPECT_NE(j2.note.find("held at the bracket's end 0.632, where 2 creep runs"), std::string::npos) << j2.note;
  // Beside it, for `status`: where half the packings flow (here a clean step 0.63 - 0.632).
  EXPECT_NE(j2.flowing_fraction.find("(flowed in 20 of 22 creep runs at 6 phi)"), std::string::npos)
      << j2.flowing_fraction;
  EXPECT_EQ(j2.flowing_fraction.rfind("0.631", 0), 0u) << j2.flowing_fraction;
  int at_end = 0;
  for (const Proposal& p : plan.proposals) {
    EXPECT_EQ(p.phi, 0.632) << p.reason;  // the rest of the line is met
    at_end += p.protocol == "creep" && p.seed > 2;
  }
  EXPECT_EQ(at_end, 2) << plan.stop_text;  // the point completed once, not once per rule
  const auto four = runs_with_stuck(4);
  const RoundPlan then = propose_round(spec, 2, four, placed_of(four), Spent{}, 60);
  EXPECT_TRUE(then.lines.at(0).met()) << then.lines.at(0).note;
  EXPECT_EQ(then.stop, RoundPlan::Stop::converged) << then.stop_text;
}

// A bracket end where another seed's packing could not be prepared, with
// none prepared above it, gets no more runs (nothing is placed at or above
// the top of what packs): the line stays unconfirmed, and its note says why
// (seen: lines-vs-mu-8x8x8-intermediate at mu 0.05, end 0.658).
TEST(Adaptive, ABracketEndWhereAPackingFailedSaysItCannotBeConfirmed) {
  json j = adaptive_spec();
  j["adaptive"]["lines"] = {"J2"};
  const CampaignSpec spec = parse_campaign(j, "spec.json");
  const auto runs = runs_with_stuck(2);
  auto placed = placed_of(runs);
  placed.push_back({0.632, runs.front().sigma, runs.front().mu, "modulus", 3, true});
  const RoundPlan plan = propose_round(spec, 1, runs, placed, Spent{}, 60);
  const LineStatus& j2 = plan.lines.at(0);
  EXPECT_FALSE(j2.confirmed);
  EXPECT_NE(j2.note.find("where 2 creep runs"), std::string::npos) << j2.note;
  EXPECT_NE(j2.note.find("no more can be placed there: a packing at 0.632 could not be prepared"), std::string::npos)
      << j2.note;
  for (const Proposal& p : plan.proposals) EXPECT_LT(p.phi, 0.632) << p.reason;
  // Below a phi where packings were prepared, a packing that failed is its
  // seed's: it cuts nothing (seen: lines-vs-sigma-8x8x8, one seed at 0.6622
  // among ~130 prepared up to 0.6775).
  placed.back().phi = 0.625;
  const RoundPlan below = propose_round(spec, 1, runs, placed, Spent{}, 60);
  EXPECT_EQ(below.lines.at(0).note.find("no more can be placed"), std::string::npos) << below.lines.at(0).note;
  int at_end = 0;
  for (const Proposal& p : below.proposals) at_end += p.phi == 0.632 && p.protocol == "creep";
  EXPECT_EQ(at_end, 2) << below.stop_text;
}

// The runs that confirm phi_J2's bracket end come before every other rule:
// a round whose cap is taken by thin points deep in the Flow region (the
// lowest phi are completed first) still gives the end its runs (seen in
// lines-vs-sigma-8x8x8, round 6).
TEST(Adaptive, ABracketEndIsConfirmedBeforeThinPointsAreCompleted) {
  json j = adaptive_spec();
  j["adaptive"]["lines"] = {"J2"};
  j["adaptive"]["round_tasks"] = 3;
  const CampaignSpec spec = parse_campaign(j, "spec.json");
  std::vector<RunRecord> runs;
  for (double phi : {0.57, 0.58, 0.60, 0.61, 0.62, 0.625, 0.63})
    for (long seed = 1; seed <= (phi < 0.6 ? 2 : 4); ++seed) runs.push_back(steady_flow(phi, seed));  // 0.57, 0.58: 2
  for (long seed = 1; seed <= 2; ++seed) runs.push_back(stuck_at_0632(seed));
  const RoundPlan plan = propose_round(spec, 1, runs, placed_of(runs), Spent{}, 60);
  ASSERT_EQ(plan.proposals.size(), 3u) << plan.stop_text;
  EXPECT_FALSE(plan.lines.at(0).confirmed) << plan.lines.at(0).note;
  for (int k : {0, 1}) {
    EXPECT_EQ(plan.proposals[k].phi, 0.632);
    EXPECT_EQ(plan.proposals[k].reason, "J2: seeds.min runs at the bracket's end (held there on 2)");
  }
  EXPECT_EQ(plan.proposals[2].phi, 0.57) << plan.proposals[2].reason;  // then the thin points
}

// A point that a round's cap left with fewer than seeds.min runs of a
// protocol is completed by the next round, whatever rule placed it.
TEST(Adaptive, APointACappedRoundLeftShortIsCompletedToSeedsMin) {
  json j = adaptive_spec();
  j["adaptive"]["lines"] = {"J3"};
  const CampaignSpec spec = parse_campaign(j, "spec.json");
  // (where Delta L has vanished, above the line: no line's rule adds there)
  auto runs = cycles_with_slip({{0.61, 3.0}, {0.62, 1.0}, {0.63, 0.3}, {0.64, 0.05}, {0.65, 0.002}, {0.66, 0.001}});
  std::erase_if(runs, [](const RunRecord& r) { return r.phi == 0.66 && r.seed > 1; });  // 1 cycle at 0.66
  const RoundPlan plan = propose_round(spec, 1, runs, placed_of(runs), Spent{}, 60);
  std::set<long> seeds;
  for (const Proposal& p : plan.proposals)
    if (p.phi == 0.66) {
      EXPECT_EQ(p.protocol, "cycle");
      EXPECT_EQ(p.reason, "seeds.min runs at a point a round's cap left with 1");
      seeds.insert(p.seed);
    }
  EXPECT_EQ(seeds, (std::set<long>{2, 3, 4})) << plan.stop_text;
}

// A phi_J3 fit that stands on its points but not over the seeds (fewer than
// half its replicas converge) gets more cycles at them, not nothing.
TEST(Adaptive, AnUnstablePhiJ3GetsMoreCyclesAtItsSlippingPhi) {
  json j = adaptive_spec();
  j["adaptive"]["lines"] = {"J3"};
  const CampaignSpec spec = parse_campaign(j, "spec.json");
  // A crossover in log Delta L (the inflection's case: it never vanishes)
  // that the seeds' scatter, a factor of 2 either way, hides in most replicas.
  std::vector<RunRecord> runs =
      cycles_with_slip({{0.62, 3.0}, {0.625, 1.0}, {0.63, 0.3}, {0.635, 0.12}, {0.64, 0.1}, {0.645, 0.095}});
  for (auto& r : runs) *r.slip *= r.seed % 2 ? 2.0 : 0.5;
  const PhaseLines lines = fit_lines(runs);
  ASSERT_TRUE(lines.j3.unstable) << lines.j3.reason;
  const RoundPlan plan = propose_round(spec, 1, runs, placed_of(runs), Spent{}, 200);
  int more_cycles = 0;
  for (const Proposal& p : plan.proposals)
    more_cycles += p.protocol == "cycle" && p.reason.find("unstable") != std::string::npos;
  EXPECT_GE(more_cycles, 4) << plan.stop_text;
}

// phi_J3 fitted to the runs (60 bootstrap replicas).
LineFit j3_fit(const std::vector<RunRecord>& runs) {
  LineOptions o;
  o.bootstrap = 60;
  return fit_lines(runs, o).j3;
}
// Whether a fit is located and held at its bracket, whose upper end is `end`.
::testing::AssertionResult held_at_bracket_end(const LineFit& f, double end) {
  if (!f.ok) return ::testing::AssertionFailure() << "not located: " << f.reason;
  if (f.method != FitMethod::power_law_at_bracket) return ::testing::AssertionFailure() << "not held at a bracket";
  if (!f.bound || *f.bound != end)
    return ::testing::AssertionFailure() << "the bracket ends at " << f.bound.value_or(0) << ", not " << end;
  return ::testing::AssertionSuccess();
}

// phi_J3 held at its bracket 0.6525 - 0.655 (narrower than the precision)
// with an error above its target: more cycles go to the bracket's ends, the
// next vanished phi above them and the points above whose mean is at the
// resolution (vanished only within its error), not to the slipping phi
// below (seen: the demo box at sigma 1e-3, ~200 cycles at 0.635 - 0.665
// that left its error where it was).
TEST(Adaptive, APhiJ3HeldAtItsBracketGetsItsMoreCyclesAtTheBracket) {
  json j = adaptive_spec();
  j["adaptive"]["lines"] = {"J3"};
  const CampaignSpec spec = parse_campaign(j, "spec.json");  // precision 0.003
  auto runs = cycles_with_slip({{0.62, 1.0}, {0.63, 0.5}, {0.64, 0.2}, {0.645, 0.1}, {0.6525, 0.03}});
  const std::map<double, std::vector<double>> at_the_top = {{0.655, {0.002, 0.006, 0.010, 0.014}},
                                                            {0.66, {0.001, 0.004, 0.012, 0.015}},
                                                            {0.67, {0.003, 0.004, 0.004, 0.005}},
                                                            {0.68, {0.004, 0.008, 0.014, 0.018}}};
  for (const auto& [phi, slips] : at_the_top)
    for (std::size_t k = 0; k < slips.size(); ++k) {
      RunRecord r = testing::synthetic_run("cycle", phi, static_cast<long>(k) + 1);
      r.regime = "none";
      r.slip = slips[k];
      runs.push_back(r);
    }
  const LineFit j3 = j3_fit(runs);
  ASSERT_TRUE(held_at_bracket_end(j3, 0.655));
  ASSERT_GT(j3.phi_c_err, 0.003);  // from the replicas whose bracket moved up
  const RoundPlan plan = propose_round(spec, 1, runs, placed_of(runs), Spent{}, 60);
  std::set<double> more;
  std::string proposed;
  for (const Proposal& p : plan.proposals) {
    proposed += "\n" + std::to_string(p.phi) + " " + p.protocol + ": " + p.reason;
    if (p.reason.find("more cycles") != std::string::npos) {
      EXPECT_EQ(p.protocol, "cycle");
      more.insert(p.phi);
    }
  }
  EXPECT_EQ(more, (std::set<double>{0.6525, 0.655, 0.66, 0.68})) << proposed;
}

// Delta L falling to 0.65 and vanishing at 0.652 on one cycle: phi_J3 is
// held at the bracket 0.65 - 0.652, within the target, but its end stands
// on one cycle (seen: lines-vs-sigma-8x8x8 at 2e-3, 0.6775 on one cycle of
// 0.0082 D). The line is unconfirmed and the next round gives that end its
// seeds.min cycles, and nothing else; where a packing at the end could not
// be prepared, the note says so and nothing is placed; on four cycles the
// line is met.
TEST(Adaptive, PhiJ3HeldAtABracketNeedsSeedsMinCyclesAtItsEnd) {
  json j = adaptive_spec();
  j["adaptive"]["lines"] = {"J3"};
  const CampaignSpec spec = parse_campaign(j, "spec.json");  // precision 0.003, seeds.min 4
  auto runs_with_end_cycles = [](int cycles) {
    auto runs = cycles_with_slip({{0.62, 1.0}, {0.63, 0.5}, {0.64, 0.2}, {0.645, 0.1}, {0.65, 0.05}, {0.652, 0.005}});
    std::erase_if(runs, [&](const RunRecord& r) { return r.phi == 0.652 && r.seed > cycles; });
    return runs;
  };
  const auto one = runs_with_end_cycles(1);
  const LineFit fit = j3_fit(one);
  ASSERT_TRUE(held_at_bracket_end(fit, 0.652));
  ASSERT_LE(fit.phi_c_err, 0.003);
  const RoundPlan plan = propose_round(spec, 1, one, placed_of(one), Spent{}, 60);
  const LineStatus& j3 = plan.lines.at(0);
  EXPECT_FALSE(j3.confirmed);
  EXPECT_FALSE(j3.met());
  EXPECT_NE(j3.note.find("held at the bracket's end 0.652, where 1 stress cycles (fewer than seeds.min 4) saw Delta L vanish"),
            std::string::npos)
      << j3.note;
  ASSERT_EQ(plan.proposals.size(), 3u) << plan.stop_text;
  for (const Proposal& p : plan.proposals) {
    EXPECT_EQ(p.phi, 0.652);
    EXPECT_EQ(p.protocol, "cycle");
    EXPECT_EQ(p.reason, "J3: seeds.min runs at the bracket's end (held there on 1)");
  }
  auto placed = placed_of(one);
  placed.push_back({0.652, one.front().sigma, one.front().mu, "cycle", 2, true});
  const RoundPlan blocked = propose_round(spec, 1, one, placed, Spent{}, 60);
  EXPECT_FALSE(blocked.lines.at(0).confirmed);
  EXPECT_NE(blocked.lines.at(0).note.find("no more can be placed there: a packing at 0.652 could not be prepared"),
            std::string::npos)
      << blocked.lines.at(0).note;
  for (const Proposal& p : blocked.proposals) EXPECT_LT(p.phi, 0.652) << p.reason;
  const auto four = runs_with_end_cycles(4);
  const RoundPlan then = propose_round(spec, 2, four, placed_of(four), Spent{}, 60);
  EXPECT_TRUE(then.lines.at(0).met()) << then.lines.at(0).note;
  EXPECT_EQ(then.stop, RoundPlan::Stop::converged) << then.stop_text;
  // Cycles still moving at the end of their rest measured no Delta L: three
  // of them do not confirm the end, and three more cycles go there.
  auto moving = four;
  for (auto& r : moving)
    if (r.phi == 0.652 && r.seed > 1) r.at_rest = false;
  const RoundPlan still = propose_round(spec, 2, moving, placed_of(moving), Spent{}, 60);
  EXPECT_FALSE(still.lines.at(0).confirmed);
  EXPECT_NE(still.lines.at(0).note.find("where 1 stress cycles"), std::string::npos) << still.lines.at(0).note;
  int more = 0;
  for (const Proposal& p : still.proposals) more += p.phi == 0.652 && p.protocol == "cycle" && p.seed > 4;
  EXPECT_EQ(more, 3) << still.stop_text;
}

// A round cut short by its cap still serves every Flow & Jam point that
// phi_J1 wants jams from, not only the lowest (in the paper campaign 0.6413
// and 0.6419 kept one jam each for rounds 10 - 13 while the highest unjammed
// flow and the two lowest Flow & Jam points took every run). Here phi_J1's
// lower side is the larger (0.015 against 0.005), and three quarters of its
// runs watch the highest unjammed flow (PhiJ1sLongLowSide... below): the
// rest, 5 of the round's 24, go one to each point.
TEST(Adaptive, ACappedRoundGivesEveryPhiJ1PointItsRuns) {
  json j = adaptive_spec();
  j["adaptive"]["lines"] = {"J1"};
  j["adaptive"]["precision"] = 0.0005;  // unmet: every point wants more jams
  j["adaptive"]["round_tasks"] = 24;  // 4 to the bracket of Flow | Flow & Jam
  const CampaignSpec spec = parse_campaign(j, "spec.json");
  Random rng(5);
  std::vector<RunRecord> runs = testing::flows_near_j1(rng, 0.05, 30, 0, 2e-3);
  for (auto& r : runs) r.seed -= 100;  // seeds 1 - 8, as the campaign's own
  const RoundPlan plan = propose_round(spec, 1, runs, placed_of(runs), Spent{}, 60);
  ASSERT_EQ(plan.proposals.size(), 24u) << plan.stop_text;
  std::set<double> served;
  for (const Proposal& p : plan.proposals)
    if (p.reason.find("J1: t_jam at phi") != std::string::npos) served.insert(p.phi);
  std::string proposed;
  for (const Proposal& p : plan.proposals) proposed += "\n" + std::to_string(p.phi) + " " + p.reason;
  EXPECT_GE(served.size(), 4u) << "the round's runs went to " << served.size() << " phi:" << proposed;
}


// The paper box's creep runs at 0.60 - 0.645 when round 24 was placed
// (results/paper-sigma2e-3-mu0.1): at each phi, its flows watched without a
// jam (how many, each how long), the times its flows jammed, and its runs
// that slipped and jammed without flowing.
struct CreepPoint {
  double phi;
  int unjammed;
  double watched;
  std::vector<double> jams;
  int slipped = 0;
};
std::vector<RunRecord> creep_runs_of(const std::vector<CreepPoint>& points) {
  std::vector<RunRecord> runs;
  for (const CreepPoint& p : points) {
    long seed = 1;
    for (int k = 0; k < p.unjammed; ++k) {
      RunRecord r = testing::synthetic_run("creep", p.phi, seed++);
      r.regime = "flow";
      r.censored = true;
      r.t_end = p.watched;
      runs.push_back(r);
    }
    for (double t : p.jams) {
      RunRecord r = testing::synthetic_run("creep", p.phi, seed++);
      r.regime = "flow_then_jam";
      r.t_jam = t;
      runs.push_back(r);
    }
    for (int k = 0; k < p.slipped; ++k) {
      RunRecord r = testing::synthetic_run("creep", p.phi, seed++);
      r.regime = "slip_then_jam";
      r.t_jam = 3.0;
      runs.push_back(r);
    }
  }
  return runs;
}
const std::vector<CreepPoint> kPaperBoxAtRound24{
    {0.60, 4, 100, {}},
    {0.61, 4, 100, {}},
    {0.62, 4, 100, {}},
    {0.625, 4, 200, {}},
    {0.63, 4, 100, {}},
    {0.635, 5, 120, {}},
    {0.6362, 6, 400, {}},
    {0.6368, 16, 400, {}},
    {0.6375, 32, 343.75, {110, 113}, 2},
    {0.6381, 31, 400, {165}, 8},
    {0.6387, 29, 341.4, {40, 10, 58, 176, 89, 136, 59, 73}, 3},
    {0.6394, 4, 200, {}},
    {0.64, 3, 100, {}, 1},
    {0.6406, 17, 105.9, {32, 135, 44, 31, 15, 22, 90, 9, 37, 49, 52}, 10},
    {0.6413, 6, 166.7, {6}, 11},
    {0.6419, 0, 0, {43, 66}, 9},
    {0.6425, 0, 0, {}, 4},
    {0.645, 0, 0, {}, 4}};

// The paper campaign's adaptive section for phi_J1 alone, at a precision
// (and seeds.max, 80 at round 24).
CampaignSpec paper_box_j1_spec(double precision, int seeds_max = 80) {
  json j = adaptive_spec();
  j["adaptive"]["lines"] = {"J1"};
  j["adaptive"]["precision"] = precision;
  j["adaptive"]["seeds"] = {{"min", 4}, {"max", seeds_max}};
  j["adaptive"]["round_tasks"] = 16;
  j["adaptive"]["t_max_limit"] = 400;
  j["protocols"]["creep"]["T_max"] = 100;
  return parse_campaign(j, "spec.json");
}

// A round's phi_J1 proposals: how many, and how many of them watch 0.6368
// (the paper box's highest unjammed flow) as the rule says; every one listed.
struct J1Round {
  int runs = 0, watched = 0;
  bool watch_first = false;
  std::string listed;
};
J1Round j1_round(const RoundPlan& plan) {
  J1Round r;
  for (const Proposal& p : plan.proposals) {
    r.listed += "\n" + std::to_string(p.phi) + " " + p.reason;
    if (p.reason.rfind("J1", 0) != 0) continue;
    const bool watch = p.reason.find("rule out phi_J1") != std::string::npos;
    if (r.runs++ == 0) r.watch_first = watch;
    if (!watch) continue;
    EXPECT_EQ(p.phi, 0.6368);
    EXPECT_EQ(p.creep_t_max.value_or(0), 400.0);  // t_max_limit
    ++r.watched;
  }
  return r;
}

// phi_J1's error below it, above its target, is the steeper laws further
// below, which a long flow without a jam at the highest unjammed phi tells
// from the fit: runs go there, as many as would rule out the law at phi_J1 -
// 2 x target if none jams, in a share of the round's phi_J1 runs that is the
// lower side's part of the two sides' excess over the target (seen: the
// paper box at round 24, 2 of its 8 phi_J1 runs there).
TEST(Adaptive, PhiJ1sLongLowSideGetsItsShareOfTheRoundAtTheHighestUnjammedFlow) {
  const CampaignSpec spec = paper_box_j1_spec(0.003);
  const std::vector<RunRecord> runs = creep_runs_of(kPaperBoxAtRound24);
  LineOptions o;
  o.bootstrap = 60;
  const LineFit j1 = fit_lines(runs, o).j1;
  ASSERT_TRUE(j1.ok) << j1.reason;
  const auto [below, above] = error_bar(j1);
  ASSERT_GT(below, 0.003);
  ASSERT_GT(above, 0.003);
  ASSERT_GE(below, above);
  const double share = (below - 0.003) / (below - 0.003 + above - 0.003);
  const RoundPlan plan = propose_round(spec, 1, runs, placed_of(runs), Spent{}, 60);
  ASSERT_EQ(plan.proposals.size(), 16u) << plan.stop_text;
  const J1Round r = j1_round(plan);
  EXPECT_TRUE(r.watch_first) << r.listed;
  EXPECT_NEAR(r.watched, share * r.runs, 1.0) << "share " << share << " of " << r.runs << ":" << r.listed;
  EXPECT_GT(r.watched, 2);
  // The watch: ~3e4 tau of flow at 0.6368 (the paper box's own estimate,
  // docs/paper-comparison.md: ~34000), more than one round gives.
  const std::string& why = plan.proposals.front().reason;
  ASSERT_NE(why.find("flow, "), std::string::npos) << why;
  const double watch = std::stod(why.substr(why.find("flow, ") + 6));
  EXPECT_GT(watch, 2e4);
  EXPECT_LT(watch, 5e4);
}

// A watch longer than seeds.max allows at its phi is out of the spec's
// reach, and status says so (the paper box at 481 runs: 9e4 tau, ~225 runs,
// with seeds.max 120): the paper box at round 24 wants ~3e4 tau at 0.6368,
// ~75 runs of 400 tau, where 16 are placed; seeds.max 80 leaves 64, 200
// leaves enough. The rule places what seeds.max allows either way.
TEST(Adaptive, AWatchBeyondSeedsMaxIsReportedOutOfTheSpecsReach) {
  const std::vector<RunRecord> runs = creep_runs_of(kPaperBoxAtRound24);
  auto j1_status = [&](int seeds_max) {
    const RoundPlan plan = propose_round(paper_box_j1_spec(0.003, seeds_max), 1, runs, placed_of(runs), Spent{}, 60);
    EXPECT_GT(j1_round(plan).watched, 2) << "seeds.max " << seeds_max;
    return plan.lines.at(0);
  };
  const LineStatus tight = j1_status(80);
  ASSERT_EQ(tight.line, Line::J1);
  ASSERT_FALSE(tight.met());
  EXPECT_NE(tight.out_of_reach.find("its watch at 0.6368 needs"), std::string::npos) << tight.out_of_reach;
  EXPECT_NE(tight.out_of_reach.find("seeds.max 80 leaves 64 runs there"), std::string::npos) << tight.out_of_reach;
  const std::string& text = tight.out_of_reach;
  const int runs_needed = std::stoi(text.substr(text.find(" tau of flow without a jam (") + 28));
  EXPECT_GT(runs_needed, 64);
  EXPECT_LE(runs_needed, 200 - 16);
  EXPECT_EQ(j1_status(200).out_of_reach, "");
}

// With the side above met, every phi_J1 run of the round is the watch's.
TEST(Adaptive, PhiJ1sLowSideAloneUnmetGetsAllItsRunsAtTheHighestUnjammedFlow) {
  const CampaignSpec spec = paper_box_j1_spec(0.005);
  const std::vector<RunRecord> runs = creep_runs_of(kPaperBoxAtRound24);
  LineOptions o;
  o.bootstrap = 60;
  const auto [below, above] = error_bar(fit_lines(runs, o).j1);
  ASSERT_GT(below, 0.005);
  ASSERT_LE(above, 0.005);
  const J1Round r = j1_round(propose_round(spec, 1, runs, placed_of(runs), Spent{}, 60));
  EXPECT_GT(r.runs, 0) << r.listed;
  EXPECT_EQ(r.watched, r.runs) << r.listed;
}

// The stress campaign's creep runs at sigma 2e-3 after 796 runs
// (results/lines-vs-sigma-8x8x8; each point's unjammed flows at their mean
// length): 20 jams at 11 phi whose power law does not settle, and an
// exponential t_jam (e-fold per 0.0021 in phi) fits them better than every
// power law within reach (JamRateDivergence).
const std::vector<CreepPoint> kStressCampaignAt2e3{
    {0.5800, 4, 100, {}},     {0.5913, 4, 100, {}},  {0.6025, 4, 100, {}},
    {0.6250, 6, 100, {}},     {0.6278, 4, 200, {}},  {0.6306, 6, 166.67, {}},
    {0.6320, 4, 125, {}, 1},  {0.6327, 4, 400, {29.88}},
    {0.6334, 6, 166.67, {187.1}, 1},  {0.6341, 5, 400, {42.17}},
    {0.6348, 17, 376.47, {7.85}, 1},  {0.6355, 9, 177.78, {227.1, 12.91, 40.75, 18.05}, 2},
    {0.6362, 8, 300, {8.97, 30.97}, 3},  {0.6370, 7, 400, {35.82}},
    {0.6377, 4, 175, {23.7, 37.84}, 2},  {0.6391, 2, 200, {33.26, 41.26}, 1},
    {0.6405, 0, 0, {}, 4},    {0.6419, 1, 100, {}, 3},  {0.6443, 0, 0, {38.82, 7.59, 4.11}, 1},
    {0.6447, 0, 0, {16.85, 13.64}, 2},  {0.6475, 0, 0, {}, 4},  {0.6700, 0, 0, {}, 4}};

// Where phi_J1 is not located and its counts show no divergence, the watch
// at the highest unjammed flow is the one that would reject the
// exponential: as many runs as put it 4 in deviance above the power law's
// least if none jams, first in the round; beyond seeds.max, status says so.
TEST(Adaptive, AnUnlocatedPhiJ1WithoutADivergenceWatchesTheHighestUnjammedFlowAgainstTheExponential) {
  const std::vector<RunRecord> runs = creep_runs_of(kStressCampaignAt2e3);
  const LineFit j1 = fit_lines(runs).j1;
  ASSERT_FALSE(j1.ok) << "the case this test is about";
  ASSERT_TRUE(j1.divergence && j1.divergence->ok);
  ASSERT_LE(j1.divergence->deviance_lost, 0) << to_text(*j1.divergence);
  const JamRateDivergence& d = *j1.divergence;
  const double t_exp = d.exponential_t_jam(0.632);
  EXPECT_GT(t_exp, 4000);  // ~7700 tau: beyond the 500 tau watched there
  EXPECT_LT(t_exp, 15000);

  auto plan_with = [&](int seeds_max, double t_max_limit) {
    json j = adaptive_spec();
    j["adaptive"]["lines"] = {"J1"};
    j["adaptive"]["phi"] = {{"from", 0.58}, {"to", 0.68}};
    j["adaptive"]["seeds"] = {{"min", 4}, {"max", seeds_max}};
    j["adaptive"]["round_tasks"] = 64;  // room for the whole watch in one round
    j["adaptive"]["t_max_limit"] = t_max_limit;
    j["protocols"]["creep"]["T_max"] = 100;
    return propose_round(parse_campaign(j, "spec.json"), 1, runs, placed_of(runs), Spent{}, 60);
  };
  const RoundPlan plan = plan_with(40, 400);
  ASSERT_FALSE(plan.proposals.empty()) << plan.stop_text;
  const Proposal& first = plan.proposals.front();
  EXPECT_EQ(first.phi, 0.632);
  EXPECT_EQ(first.creep_t_max.value_or(0), 250.0);  // twice the longest run there, within t_max_limit
  EXPECT_NE(first.reason.find("J1: not located, no divergence seen: at the highest unjammed flow, "), std::string::npos)
      << first.reason;
  EXPECT_NE(first.reason.find("rule out an exponential t_jam (no divergence; e-fold per 0.0021 in phi"),
            std::string::npos)
      << first.reason;
  const double tau = std::stod(first.reason.substr(first.reason.find("flow, ") + 6));
  EXPECT_NEAR(tau, 2 * t_exp, 0.05 * tau);  // 4 in deviance, each tau adding 2 / t_jam (2 digits printed)
  int watched = 0;
  for (const Proposal& p : plan.proposals) watched += p.phi == 0.632 && p.reason == first.reason;
  EXPECT_EQ(watched, 40 - 5) << "seeds.max 40 less the 5 runs there";
  const LineStatus& status = plan.lines.at(0);
  EXPECT_NE(status.out_of_reach.find("its watch at 0.632 needs"), std::string::npos) << status.out_of_reach;
  EXPECT_NE(status.out_of_reach.find("to rule out an exponential t_jam"), std::string::npos) << status.out_of_reach;
  EXPECT_EQ(status.divergence, to_text(d));  // status shows the test the watch answers
  // With room for it, the watch is what it needs and nothing is out of reach.
  const RoundPlan roomy = plan_with(200, 400);
  int placed = 0;
  for (const Proposal& p : roomy.proposals) placed += p.phi == 0.632 && p.reason.find("rule out an exponential") != std::string::npos;
  EXPECT_EQ(placed, static_cast<int>(std::ceil(2 * t_exp / 250))) << roomy.proposals.front().reason;
  EXPECT_EQ(roomy.lines.at(0).out_of_reach, "");
}

}  // namespace
}  // namespace jamfarm
