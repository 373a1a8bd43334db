// The aggregator on synthetic runs with known answers, and on a real catalog.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <tuple>

#include "aggregator/export.hpp"
#include "aggregator/lines.hpp"
#include "aggregator/pooled_spread.hpp"
#include "aggregator/statistics.hpp"
#include "aggregator/watch_window.hpp"
#include "catalog/catalog.hpp"
#include "engine/random.hpp"
#include "scheduler/farm.hpp"
#include "tests/farm_fixtures.hpp"
#include "tests/synthetic_executor.hpp"
#include "tests/synthetic_flows.hpp"

namespace jamfarm {
namespace {

namespace fs = std::filesystem;

double gaussian(Random& r) {
  double g = 0;
  for (int k = 0; k < 12; ++k) g += r.uniform();
  return g - 6.0;
}

RunRecord creep_run(double phi, long seed) { return testing::synthetic_run("creep", phi, seed); }

// (The flows watched for a jam, tests/synthetic_flows.hpp, are at sigma
// 3e-3: a (sigma, mu) of their own.)
using testing::flow_watched_for_jam;
using testing::flows_near_j1;

TEST(CensoredJammingTime, MaximumLikelihoodIsUnbiasedWhereTheNaiveMeanIsNot) {
  // Exponential jamming times of mean 10, runs cut at T = 10: most runs are
  // censored, and the jammed ones are the short ones.
  Random rng(3);
  double mle = 0, naive = 0;
  const int draws = 400;
  for (int d = 0; d < draws; ++d) {
    std::vector<RunRecord> runs;
    for (int s = 0; s < 50; ++s) {
      RunRecord r = creep_run(0.62, s);
      const double t = -10.0 * std::log(1.0 - rng.uniform());
      if (t < 10.0) {
        r.regime = "flow_then_jam";
        r.t_jam = t;
      } else {
        r.regime = "flow";
        r.censored = true;
        r.t_end = 10.0;
      }
      runs.push_back(r);
    }
    const PointSummary p = summarize_point(runs);
    ASSERT_TRUE(p.t_jam);
    mle += p.t_jam->value / draws;
    naive += p.naive_t_jam / draws;
  }
  EXPECT_NEAR(mle, 10.0, 0.4);   // unbiased (to the 1/d bias of the estimator, ~2% here)
  EXPECT_LT(naive, 5.0);         // the naive mean of the jammed runs: ~4.2
}

TEST(Regions, RulesOnHandMadePoints) {
  auto point = [](std::vector<std::string> regimes) {
    std::vector<RunRecord> runs;
    long s = 0;
    for (const auto& g : regimes) {
      RunRecord r = creep_run(0.62, ++s);
      r.regime = g;
      if (g != "flow") r.t_jam = 1.0;
      else r.t_end = 10;
      runs.push_back(r);
    }
    return std::string(to_string(summarize_point(runs).region));
  };
  EXPECT_EQ(point({"flow", "flow", "flow"}), "Flow");
  EXPECT_EQ(point({"flow", "flow_then_jam", "flow"}), "Flow & Jam");
  EXPECT_EQ(point({"flow_then_jam", "flow_then_jam"}), "Flow & Jam");
  EXPECT_EQ(point({"flow", "slip_then_jam"}), "Flow & Jam");  // flows at this point, and jams too
  EXPECT_EQ(point({"slip_then_jam", "slip_then_jam", "jam"}), "Slip & Jam");
  EXPECT_EQ(point({"slip_then_jam", "jam"}), "Jam");
  EXPECT_EQ(point({"jam", "jam", "slip_then_jam"}), "Jam");
  EXPECT_EQ(point({"runaway", "flow"}), "Flow");  // runaways are left out
  // Ordered runs are left out unless asked.
  std::vector<RunRecord> runs{creep_run(0.6, 1), creep_run(0.6, 2)};
  runs[0].regime = "flow";
  runs[1].regime = "jam";
  runs[1].t_jam = 1;
  runs[1].ordered = true;
  EXPECT_EQ(summarize_point(runs).region, Region::flow);
  EXPECT_EQ(summarize_point(runs).ordered_left_out, 1);
  AggregateOptions keep;
  keep.include_ordered = true;
  EXPECT_EQ(summarize_point(runs, keep).region, Region::flow_and_jam);
}

TEST(PowerLawFit, RecoversAnExactLaw) {
  FitData d;
  for (double phi : {0.58, 0.59, 0.6, 0.61, 0.615, 0.62}) {
    d.phi.push_back(phi);
    d.y.push_back(3e-4 * std::pow(0.625 - phi, -0.75));
    d.err.push_back(0.01 * d.y.back());
  }
  const PowerLaw f = fit_power_law(d, CriticalSide::above_data);
  ASSERT_TRUE(f.ok) << f.reason;
  EXPECT_NEAR(f.phi_c, 0.625, 1e-6);
  EXPECT_NEAR(f.exponent, -0.75, 1e-4);
  EXPECT_NEAR(f.amplitude, 3e-4, 1e-7);
  FitData few = d;
  few.phi.resize(3);
  few.y.resize(3);
  few.err.resize(3);
  EXPECT_FALSE(fit_power_law(few, CriticalSide::above_data).ok);
}

TEST(PowerLawFit, AFitThatRunsOntoADataPointIsNoDivergence) {
  // The demo's jamming times once: 82, 15, 28, 38 tau at 0.6 - 0.6075, no
  // trend; the best "law" diverges at 0.6 itself with an exponent of 0.08.
  FitData d;
  d.phi = {0.6, 0.6025, 0.605, 0.6075};
  d.y = {82.4725, 15.0875, 27.925, 38.19};
  d.err = {41.2363, 7.54375, 19.746, 38.19};
  const PowerLaw f = fit_power_law(d, CriticalSide::below_data);
  EXPECT_FALSE(f.ok) << "phi_c " << f.phi_c << ", exponent " << f.exponent;
  EXPECT_NE(f.reason.find("on the nearest point itself"), std::string::npos) << f.reason;
  // A real divergence just below the data is still found.
  FitData near = d;
  for (std::size_t i = 0; i < near.phi.size(); ++i) {
    near.y[i] = 0.05 * std::pow(near.phi[i] - 0.5995, -1.0);
    near.err[i] = 0.05 * near.y[i];
  }
  const PowerLaw g = fit_power_law(near, CriticalSide::below_data);
  ASSERT_TRUE(g.ok) << g.reason;
  EXPECT_NEAR(g.phi_c, 0.5995, 1e-5);
  // So is one closer than the 1e-4 phi grid to the nearest point, when the
  // other points show its exponent: eta of flows up to 5e-5 below phi_J2
  // (a fine grid of the synthetic lines, 3% scatter).
  FitData close;
  int k = 0;
  for (double phi : {0.6, 0.605, 0.61, 0.6135, 0.615, 0.6165, 0.618, 0.6195}) {
    close.phi.push_back(phi);
    close.y.push_back(1e-4 * std::pow(0.61955 - phi, -0.75) * (k++ % 2 ? 1.03 : 0.97));
    close.err.push_back(0.03 * close.y.back());
  }
  const PowerLaw h = fit_power_law(close, CriticalSide::above_data);
  ASSERT_TRUE(h.ok) << h.reason;
  EXPECT_NEAR(h.phi_c, 0.61955, 5e-5);
  EXPECT_NEAR(h.exponent, -0.75, 0.1);
}

TEST(PowerLawFit, FlowsThatNeverJammedBoundTheDivergenceWhereTheJamsAloneCannot) {
  // The paper box's flows after round 8 (results/paper-sigma2e-3-mu0.1):
  // t_jam at the four phi where flows jammed (one or two jams each) has no
  // trend a power law can pin; the flows that never jammed (0.6375: none in
  // 5000 tau of flow) say where the jamming rate vanishes.
  const std::vector<Count> jammed{{0.6387, 1, 239.57}, {0.6406, 2, 367.59}, {0.6413, 1, 205.64}, {0.6419, 1, 43.32}};
  FitData logs = counted_data(jammed);
  logs.counts.clear();  // the same t_jam fitted as values in log space
  EXPECT_FALSE(fit_power_law(logs, CriticalSide::below_data).ok);
  std::vector<Count> watched = jammed;
  const std::vector<double> none_phi{0.60, 0.61, 0.62, 0.625, 0.63, 0.635, 0.6375, 0.6381, 0.6394, 0.64};
  const std::vector<double> none_time{400, 400, 400, 800, 400, 400, 5000, 2400, 800, 300};
  for (std::size_t i = 0; i < none_phi.size(); ++i) watched.push_back({none_phi[i], 0, none_time[i]});
  const FitData d = counted_data(watched);
  ASSERT_EQ(d.phi.size(), 4u);
  EXPECT_DOUBLE_EQ(d.y[1], 183.795);  // t_jam = the flow time / the jams
  const PowerLaw f = fit_power_law(d, CriticalSide::below_data);
  ASSERT_TRUE(f.ok) << f.reason;
  // The deviance profiled over phi_c is nearly flat from 0.630 to 0.6375
  // (7.6, 7.36 at 0.636, 7.45: these counts do not pin phi_J1, the
  // bootstrap says so) and rises steeply above: the fit lands in that
  // valley, with a steep divergence, not on the nearest jam.
  EXPECT_GT(f.phi_c, 0.6300);
  EXPECT_LT(f.phi_c, 0.6380);
  EXPECT_LT(f.exponent, -1.0);
  // Flows without a jam on the far side of phi_c (the Flow region) change nothing.
  std::vector<Count> exact{{0.60, 0, 1e4}, {0.61, 0, 1e4}};
  for (double phi : {0.63, 0.64, 0.65, 0.66}) exact.push_back({phi, 10, 10 * 0.01 * std::pow(phi - 0.62, -2.0)});
  const PowerLaw g = fit_power_law(counted_data(exact), CriticalSide::below_data);
  ASSERT_TRUE(g.ok) << g.reason;
  EXPECT_NEAR(g.phi_c, 0.62, 1e-6);
  EXPECT_NEAR(g.exponent, -2.0, 1e-4);
}

TEST(PowerLawFit, ACountFitDoesNotFallIntoTheOverflowOfItsExpectedCounts) {
  // A synthetic grid (bench/README.md, true error: step 0.0015, 16 seeds,
  // 120 tau, phi_J1 drawn near 0.600): its deviance profiled over phi_c is
  // least at 0.599 (alpha ~1.45), but the fit once came out "on the nearest
  // point" with an exponent of 270, where every expected count overflowed
  // and each jam's deviance read NaN -> 0: a perfect fit of nothing.
  std::vector<Count> counts;
  for (int i = 0; i <= 26; ++i) counts.push_back({0.56 + 0.0015 * i, 0, 1920.0});
  const std::vector<std::tuple<double, int, double>> jams{
      {0.6005, 1, 1879.2}, {0.6020, 8, 1466.4}, {0.6035, 12, 1296.6}, {0.6050, 14, 853.3}, {0.6065, 10, 1161.9},
      {0.6080, 15, 689.8}, {0.6095, 13, 814.5},  {0.6110, 15, 709.1},  {0.6125, 16, 436.3}, {0.6140, 14, 524.4},
      {0.6155, 16, 243.1}, {0.6170, 16, 359.1},  {0.6185, 16, 114.8}};
  for (const auto& [phi, k, t] : jams) counts.push_back({phi, k, t});
  const PowerLaw f = fit_power_law(counted_data(counts), CriticalSide::below_data);
  ASSERT_TRUE(f.ok) << f.reason;
  EXPECT_NEAR(f.phi_c, 0.599, 0.0005);
  EXPECT_NEAR(f.exponent, -1.46, 0.2);
}

// The counts of an adaptive campaign on the synthetic engine (bench/README.md,
// universe 13: phi_J1 = 0.5992, alpha 1.75) that stopped on phi_J1 = 0.6020
// +- 0.0006, 4.7 errors from the truth: the jams at 0.6038 - 0.6175 and the
// long flows at 0.6025 that did not jam pin phi_J1 from above, but below it
// a steeper law fits nearly as well, and replicas drawn from the fit (its
// bootstrap) never go there. Its profile deviance does: the 95% interval
// reaches below the truth, and two quoted errors reach as far.
const std::vector<std::tuple<double, int, double>> kCountsThatStoppedHigh{
    {0.56, 0, 120.0},      {0.58, 0, 120.0},      {0.59, 0, 120.0},     {0.60, 0, 360.0},
    {0.6025, 0, 720.0},    {0.6038, 3, 375.4255}, {0.605, 4, 669.5422}, {0.6075, 2, 245.5961},
    {0.61, 7, 220.1717},   {0.615, 8, 212.9929},  {0.6171, 4, 86.7868}, {0.6175, 4, 71.5413}};

std::vector<Count> counts_that_stopped_high() {
  std::vector<Count> counts;
  for (const auto& [phi, k, t] : kCountsThatStoppedHigh) counts.push_back({phi, k, t});
  return counts;
}

TEST(PowerLawFit, TheProfileOfFewJamsReachesTheSteeperLawsBelowTheFit) {
  const FitData data = counted_data(counts_that_stopped_high());
  const PowerLaw f = fit_power_law(data, CriticalSide::below_data);
  ASSERT_TRUE(f.ok) << f.reason;
  const ProfileInterval i68 = count_profile_interval(data, f.phi_c, 0.56, 1.0);
  const ProfileInterval i95 = count_profile_interval(data, f.phi_c, 0.56, 4.0);
  ASSERT_TRUE(i68.ok && i95.ok);
  EXPECT_LE(i95.lo, i68.lo);
  EXPECT_GE(i95.hi, i68.hi);
  EXPECT_LT(i95.hi, 0.6038);                   // below the lowest jam
  EXPECT_LT(i95.lo, 0.5992);                   // the truth inside
  EXPECT_GT(f.phi_c - i95.lo, 3 * (i95.hi - f.phi_c));  // long below, short above
  EXPECT_GT(f.phi_c - i95.lo, 4 * (f.phi_c - i68.lo));  // far from a parabola
}

// A law held at a phi_c below the fit (count_profiled_law): at the fit's own
// phi_c it is the least, at the 95% interval's lower end 4 above it, and a
// watch at the highest unjammed flow long enough that it expects one jam
// there, in which none comes, raises it by up to 2 (the deviance of a count
// of none where one is expected; its exponent refitted takes some back).
TEST(PowerLawFit, ALawHeldBelowTheFitIsRuledOutByAWatchWhereItExpectsJams) {
  const std::vector<Count> counts = counts_that_stopped_high();
  const FitData data = counted_data(counts);
  const PowerLaw f = fit_power_law(data, CriticalSide::below_data);
  ASSERT_TRUE(f.ok) << f.reason;
  const ProfileInterval i95 = count_profile_interval(data, f.phi_c, 0.56, 4.0);
  ASSERT_TRUE(i95.ok);
  const ProfiledLaw at_fit = count_profiled_law(data, f.phi_c, 0.56);
  ASSERT_TRUE(at_fit.ok);
  EXPECT_LT(at_fit.excess, 0.05);
  EXPECT_NEAR(evaluate(at_fit.law, 0.61), evaluate(f, 0.61), 0.05 * evaluate(f, 0.61));
  const ProfiledLaw at_lo = count_profiled_law(data, i95.lo, 0.56);
  ASSERT_TRUE(at_lo.ok);
  EXPECT_EQ(at_lo.law.phi_c, i95.lo);
  EXPECT_NEAR(at_lo.excess, 4.0, 0.25);
  EXPECT_LT(at_lo.law.exponent, f.exponent);  // steeper
  // One jam expected at the highest unjammed flow, 0.6025, and none seen.
  std::vector<Count> watched = counts;
  Count& top = watched[4];
  ASSERT_EQ(top.phi, 0.6025);
  top.exposure += evaluate(at_lo.law, top.phi);
  const ProfiledLaw after = count_profiled_law(counted_data(watched), i95.lo, 0.56);
  ASSERT_TRUE(after.ok);
  EXPECT_GT(after.excess, at_lo.excess + 0.5);
  EXPECT_LT(after.excess, at_lo.excess + 2.0 + 1e-9);
}

// Another work's exponent put to the counts (count_law_at_exponent): the
// counts of a law of alpha 2 at 0.62 held at alpha 2 give that law back, and
// no excess; the campaign that stopped high (its truth alpha 1.75) admits
// 1.75; a t_jam that only grows exponentially (e-fold per 0.001, watched
// long below its jams) rejects it, as the paper box's counts are asked.
TEST(PowerLawFit, AnExponentHeldIsAdmittedByItsOwnLawAndRejectedByAnExponential) {
  std::vector<Count> exact{{0.60, 0, 1e4}, {0.61, 0, 1e4}};
  for (double phi : {0.63, 0.64, 0.65, 0.66}) exact.push_back({phi, 10, 10 * 0.01 * std::pow(phi - 0.62, -2.0)});
  const ProfiledLaw own = count_law_at_exponent(counted_data(exact), -2.0, 0.5);
  ASSERT_TRUE(own.ok);
  EXPECT_NEAR(own.law.phi_c, 0.62, 1e-5);
  EXPECT_NEAR(own.law.amplitude, 0.01, 1e-4);
  EXPECT_LT(own.excess, 1e-3);
  // Held at alpha 1, phi_c moves up toward the jams to make up for it, and
  // 10 jams at each of 4 phi do not reject it (excess 0.93): an exponent
  // and phi_c trade off, and only many jams close to phi_J1 separate them.
  const ProfiledLaw flatter = count_law_at_exponent(counted_data(exact), -1.0, 0.5);
  ASSERT_TRUE(flatter.ok);
  EXPECT_GT(flatter.law.phi_c, 0.625);
  EXPECT_GT(flatter.excess, 0.1);
  EXPECT_LT(flatter.excess, 3.84);

  const FitData high = counted_data(counts_that_stopped_high());
  const ProfiledLaw truth = count_law_at_exponent(high, -1.75, 0.56);
  ASSERT_TRUE(truth.ok);
  EXPECT_LT(truth.law.phi_c, 0.6038);  // below the lowest jam
  EXPECT_GT(truth.law.phi_c, 0.59);
  EXPECT_LT(truth.excess, 3.84);  // admitted at 95%

  // Expected counts, rounded: 8 runs of 400 tau at 0.630 - 0.642.
  std::vector<Count> exponential;
  for (int i = 0; i <= 12; ++i) {
    const double phi = 0.630 + 0.001 * i, t_jam = 50 * std::exp(-(phi - 0.642) / 0.001);
    const int jams = static_cast<int>(std::lround(3200 / t_jam));
    exponential.push_back({phi, jams, 3200.0});
  }
  const FitData steep = counted_data(exponential);
  ASSERT_GE(steep.phi.size(), 5u);
  const ProfiledLaw paper = count_law_at_exponent(steep, -1.75, 0.5);
  ASSERT_TRUE(paper.ok);
  EXPECT_LT(paper.law.phi_c, steep.phi.front());
  EXPECT_GT(paper.excess, 3.84) << "phi_c " << paper.law.phi_c;
  // Too few counts, or none with a jam: not ok.
  EXPECT_FALSE(count_law_at_exponent(counted_data({{0.63, 0, 400.0}}), -1.75, 0.5).ok);
}

TEST(PowerLawFit, TheProfilesBestIsTheFreeFitWhereThatSettles) {
  std::vector<Count> exact{{0.60, 0, 1e4}, {0.61, 0, 1e4}};
  for (double phi : {0.63, 0.64, 0.65, 0.66}) exact.push_back({phi, 10, 10 * 0.01 * std::pow(phi - 0.62, -2.0)});
  const ProfiledLaw best = count_profile_best(counted_data(exact), 0.5);
  ASSERT_TRUE(best.ok);
  EXPECT_NEAR(best.law.phi_c, 0.62, 1e-4);
  EXPECT_NEAR(best.law.exponent, -2.0, 0.01);
  EXPECT_LT(best.law.deviance, 1e-3);
  EXPECT_FALSE(best.law.at_bound);
  EXPECT_FALSE(count_profile_best(counted_data({{0.63, 0, 400.0}}), 0.5).ok);  // no jam
}

// The stress campaign's counts at sigma 2e-3 (results/lines-vs-sigma-8x8x8,
// 796 runs; phi, jams, flow time): 20 jams at 11 phi whose free fit runs
// toward the exponential and does not settle.
const std::vector<Count> kStressCampaignCounts2e3{
    {0.5800, 0, 400.0},  {0.5913, 0, 400.0},  {0.6025, 0, 400.0},  {0.6250, 0, 600.0},  {0.6278, 0, 800.0},
    {0.6306, 0, 1000.0}, {0.6320, 0, 500.0},  {0.6327, 1, 1629.9}, {0.6334, 1, 1187.1}, {0.6341, 1, 2042.2},
    {0.6348, 1, 6407.9}, {0.6355, 4, 1898.8}, {0.6362, 2, 2439.9}, {0.6370, 1, 2835.8}, {0.6377, 2, 761.5},
    {0.6391, 2, 474.5},  {0.6419, 0, 100.0},  {0.6443, 3, 50.5},   {0.6447, 2, 30.5}};

TEST(JamRateDivergence, WhereTheFreeFitDoesNotSettleItIsTestedAgainstTheProfilesBest) {
  const FitData data = counted_data(kStressCampaignCounts2e3);
  const PowerLaw free = fit_power_law(data, CriticalSide::below_data);
  ASSERT_FALSE(free.ok || free.no_divergence) << "the case this test is about: the free fit does not settle";
  EXPECT_NE(free.reason.find("did not converge"), std::string::npos) << free.reason;

  const ProfiledLaw best = count_profile_best(data, 0.58);
  ASSERT_TRUE(best.ok);
  EXPECT_TRUE(best.law.at_bound) << "alpha " << -best.law.exponent;  // the counts would take a steeper law still
  const JamRateDivergence d = jam_rate_divergence(data, 0.58);
  ASSERT_TRUE(d.ok) << d.reason;
  EXPECT_TRUE(d.from_profile);
  EXPECT_NEAR(d.power_law_deviance, best.law.deviance, 1e-9);
  // An exponential (e-fold per ~0.002) fits better than every power law within reach: no divergence.
  EXPECT_NEAR(d.efold, 0.0021, 0.0003) << to_text(d);
  EXPECT_LE(d.deviance_lost, 0) << to_text(d);
  EXPECT_EQ(d.p_no_divergence, 1.0);
  EXPECT_NE(to_text(d).find("fits the counts better than every power law with alpha up to 12 and phi_J1 down to 0.5800"),
            std::string::npos)
      << to_text(d);

  // The friction campaign's counts at mu 0.5 (4 jams at 3 phi, none in the
  // flows above them): the best law's t_jam grows with phi, no divergence.
  const FitData rising = counted_data({{0.5600, 0, 400.0}, {0.5669, 0, 400.0}, {0.5738, 0, 200.0}, {0.5807, 0, 400.0},
                                       {0.5841, 0, 200.0}, {0.5858, 0, 200.0}, {0.5867, 0, 200.0}, {0.5875, 2, 716.4},
                                       {0.5888, 1, 77.6},  {0.5901, 0, 200.0}, {0.5915, 1, 494.0}, {0.5928, 0, 200.0},
                                       {0.5942, 0, 200.0}});
  const JamRateDivergence r = jam_rate_divergence(rising, 0.56);
  ASSERT_TRUE(r.ok) << r.reason;
  EXPECT_TRUE(r.power_law_found_none) << to_text(r);
  EXPECT_GE(r.law.exponent, 0) << to_text(r);
  EXPECT_EQ(r.p_no_divergence, 1.0);
  EXPECT_NE(to_text(r).find("has t_jam flat or falling as phi falls"), std::string::npos) << to_text(r);
}

// Counts (phi, jams, time watched) as creep runs: each jam a flow that
// jammed at the mean time, each point without one a flow watched that long.
std::vector<RunRecord> runs_of_counts(const std::vector<std::tuple<double, int, double>>& counts) {
  std::vector<RunRecord> runs;
  long seed = 1;
  for (const auto& [phi, k, t] : counts) {
    if (k == 0) {
      RunRecord r = jamfarm::testing::synthetic_run("creep", phi, seed++);
      r.regime = "flow";
      r.censored = true;
      r.t_end = t;
      runs.push_back(r);
    }
    for (int j = 0; j < k; ++j) {
      RunRecord r = jamfarm::testing::synthetic_run("creep", phi, seed++);
      r.regime = "flow_then_jam";
      r.t_jam = t / k;
      runs.push_back(r);
    }
  }
  return runs;
}

// A point without runs (one an adaptive spec has just added) says so, not "()".
TEST(Lines, APointWithoutRunsSaysItHasNone) {
  const PhaseLines lines = fit_lines({});
  for (const LineFit* f : {&lines.j1, &lines.j2, &lines.j3}) {
    EXPECT_FALSE(f->ok);
    EXPECT_EQ(f->reason, "no finished runs at this (sigma, mu)");
  }
}

TEST(Lines, PhiJ1sErrorSpansItsProfileInterval) {
  const std::vector<RunRecord> runs = runs_of_counts(kCountsThatStoppedHigh);
  LineOptions o;
  o.bootstrap = 60;
  const LineFit j1 = fit_lines(runs, o).j1;
  ASSERT_TRUE(j1.ok) << j1.reason;
  const PowerLaw fit = fit_power_law(j1.data, CriticalSide::below_data);
  const ProfileInterval i95 = count_profile_interval(j1.data, fit.phi_c, 0.5, 4.0);
  ASSERT_TRUE(fit.ok && i95.ok);
  EXPECT_GE(j1.phi_c_err, 0.5 * (fit.phi_c - i95.lo) - 1e-12);  // two errors reach the interval's far end
  EXPECT_LE(std::abs(j1.phi_c - 0.5992), 2 * j1.phi_c_err) << j1.phi_c << " +- " << j1.phi_c_err;
  // The interval itself, as phase_diagram.json gives it: loose below, tight above.
  ASSERT_TRUE(j1.profile_95.has_value());
  EXPECT_LT(j1.profile_95->first, 0.5992);
  EXPECT_LT(j1.profile_95->second, 0.6038);
  EXPECT_GT(fit.phi_c - j1.profile_95->first, 3 * (j1.profile_95->second - fit.phi_c));
  // Its error bar as the tables and plots draw it: the long side below,
  // the short one above, the quoted error the larger.
  const auto [below, above] = error_bar(j1);
  EXPECT_DOUBLE_EQ(below, j1.phi_c_err);
  EXPECT_LT(above, 0.5 * below);
  EXPECT_GE(above, 0.5 * (j1.profile_95->second - fit.phi_c) - 1e-12);
  EXPECT_EQ(phi_text(j1), estimate_text(j1.phi_c, below, above, 4));
  EXPECT_NE(phi_text(j1).find(" -"), std::string::npos) << phi_text(j1);
}

// phi_J1 with another work's alpha held (LineOptions::alpha_held, `export
// --alpha-held`): fitted only when asked; the campaign whose truth is alpha
// 1.75 admits it, a t_jam that grows e-fold per 0.001 rejects it.
TEST(Lines, PhiJ1WithAnotherWorksAlphaHeldSaysWhatItCosts) {
  LineOptions o;
  o.bootstrap = 4;
  EXPECT_FALSE(fit_lines(runs_of_counts(kCountsThatStoppedHigh), o).j1.alpha_held.has_value());
  o.alpha_held = 1.75;
  const LineFit j1 = fit_lines(runs_of_counts(kCountsThatStoppedHigh), o).j1;
  ASSERT_TRUE(j1.alpha_held && j1.alpha_held->ok);
  EXPECT_DOUBLE_EQ(j1.alpha_held->law.exponent, -1.75);
  EXPECT_GT(j1.alpha_held->law.phi_c, 0.59);
  EXPECT_LT(j1.alpha_held->law.phi_c, 0.6038);
  EXPECT_LT(j1.alpha_held->excess, 3.84);
  const std::string admitted = alpha_held_text(1.75, *j1.alpha_held);
  EXPECT_EQ(admitted.rfind("with alpha held at 1.75: phi_J1 0.60", 0), 0u) << admitted;
  EXPECT_NE(admitted.find("in deviance against alpha free (p = 0.1"), std::string::npos) << admitted;
  std::vector<std::tuple<double, int, double>> exponential;
  for (int i = 0; i <= 12; ++i) {
    const double phi = 0.630 + 0.001 * i;
    exponential.emplace_back(phi, static_cast<int>(std::lround(3200 / (50 * std::exp(-(phi - 0.642) / 0.001)))), 3200.0);
  }
  const LineFit steep = fit_lines(runs_of_counts(exponential), o).j1;
  ASSERT_TRUE(steep.alpha_held && steep.alpha_held->ok);
  EXPECT_GT(steep.alpha_held->excess, 6.63);  // rejected at 99%
  EXPECT_NE(alpha_held_text(1.75, *steep.alpha_held).find("(p = 0.00"), std::string::npos)
      << alpha_held_text(1.75, *steep.alpha_held);
}

TEST(Export, APhiJ1WithJamsAtManyPhiButNoDivergenceAsksForLongerWatchesBelowThem) {
  std::vector<std::tuple<double, int, double>> counts;
  for (const Count& c : kStressCampaignCounts2e3) counts.emplace_back(c.phi, c.events, c.exposure);
  const PhaseLines lines = fit_lines(runs_of_counts(counts));
  ASSERT_FALSE(lines.j1.ok);
  const std::string advice = missing_line_advice(lines.j1, 2e-3, 0.1);
  EXPECT_EQ(advice.find("It needs at least 4 phi"), std::string::npos) << advice;  // it has 11
  EXPECT_NE(advice.find("Its 11 phi where flows jammed are there, but they show no divergence"), std::string::npos)
      << advice;
  EXPECT_NE(advice.find("fits the counts better than every power law"), std::string::npos) << advice;
  EXPECT_NE(advice.find("longer watches below the lowest jam (0.6327)"), std::string::npos) << advice;
  // Too few phi with a jam: what it needs.
  const PhaseLines few = fit_lines(runs_of_counts({{0.60, 0, 400.0}, {0.62, 1, 300.0}, {0.63, 2, 100.0}}));
  ASSERT_FALSE(few.j1.ok);
  EXPECT_NE(missing_line_advice(few.j1, 2e-3, 0.1).find("It needs at least 4 phi"), std::string::npos);
}

TEST(Line, AnAsymmetricEstimateSaysBothSidesAndASymmetricOneItsPlusMinus) {
  EXPECT_EQ(estimate_text(0.58, 0.01, 0.0025, 4), "0.5800 -0.0100 +0.0025");
  EXPECT_EQ(estimate_text(0.6425, 0.0003, 0.0003, 4), "0.6425 +- 0.0003");
  EXPECT_EQ(estimate_text(0.6425, 0.00004, 0.0003, 4), "0.64250 -0.00004 +0.00030");
}

// The paper box's counts after round 10 (results/paper-sigma2e-3-mu0.1):
// nine jams at four phi. A replica that loses a point's jams cannot be
// fitted, so the bootstrap fails in most of them and phi_J1 is not located;
// what the counts do say, their profile intervals, comes with the reason.
TEST(Lines, AnUnstablePhiJ1SaysWhereItsCountsPutIt) {
  const std::vector<RunRecord> runs = runs_of_counts({{0.63, 0, 400},
                                                      {0.635, 0, 400},
                                                      {0.6375, 0, 5000},
                                                      {0.6381, 0, 4800},
                                                      {0.6387, 3, 3207.75},
                                                      {0.6394, 0, 800},
                                                      {0.64, 0, 300},
                                                      {0.6406, 4, 842.59},
                                                      {0.6413, 1, 305.64},
                                                      {0.6419, 1, 43.32}});
  const LineFit j1 = fit_lines(runs).j1;
  EXPECT_FALSE(j1.ok);
  ASSERT_TRUE(j1.unstable) << j1.reason;
  EXPECT_NE(j1.reason.find("profile deviance puts it in 0.637"), std::string::npos) << j1.reason;
  EXPECT_NE(j1.reason.find(" - 0.6387 (95%"), std::string::npos) << j1.reason;
}

// Synthetic catalogs from known laws, with noise between seeds: over many
// draws the fitted values fall within their reported (bootstrap) errors about
// as often as a standard error promises.
TEST(Lines, FittedLinesCoverTheTruthWithinTheirErrors) {
  const double phi_J2 = 0.625, gamma = 0.75, B = 2e-4;
  const double phi_J1 = 0.60, alpha = 1.75, A = 0.05;
  int covered2 = 0, covered1 = 0, fits2 = 0, fits1 = 0, covered_g = 0;
  const int draws = 30;
  LineOptions o;
  o.bootstrap = 60;
  for (int d = 0; d < draws; ++d) {
    Random rng(mix_seed(11, static_cast<std::uint64_t>(d)));
    std::vector<RunRecord> runs, jams;
    // eta: steady flows below phi_J2, 10% scatter between seeds.
    for (double phi : {0.57, 0.58, 0.59, 0.60, 0.605, 0.61, 0.615, 0.62})
      for (long s = 1; s <= 8; ++s) {
        RunRecord r = creep_run(phi, s);
        r.regime = "flow";
        r.eta = B * std::pow(phi_J2 - phi, -gamma) * std::exp(0.1 * gaussian(rng));
        r.v_s = r.sigma * 8 / *r.eta;
        r.t_end = 1e9;
        r.censored = true;
        runs.push_back(r);
      }
    // t_jam: exponential, mean A (phi - phi_J1)^-alpha, above phi_J1, censored at T.
    for (double phi : {0.605, 0.61, 0.615, 0.62, 0.63, 0.64})
      for (long s = 1; s <= 30; ++s) {
        const double tau = A * std::pow(phi - phi_J1, -alpha);
        jams.push_back(flow_watched_for_jam(phi, 100 + s, tau, 3 * tau, rng));
      }
    const PhaseLines l = fit_lines(runs, o);
    const PhaseLines lj = fit_lines(jams, o);
    if (l.j2.ok) {
      ++fits2;
      // Nothing above 0.62 was run: no bound, and the line lies that far beyond the last flow.
      EXPECT_FALSE(l.j2.bound);
      EXPECT_TRUE(extrapolated(l.j2));
      EXPECT_DOUBLE_EQ(beyond_data(l.j2), l.j2.phi_c - 0.62);
      covered2 += std::abs(l.j2.phi_c - phi_J2) <= 2 * l.j2.phi_c_err;
      covered_g += std::abs(l.j2.exponent - gamma) <= 2 * l.j2.exponent_err;
    }
    if (lj.j1.ok) {
      ++fits1;
      covered1 += std::abs(lj.j1.phi_c - phi_J1) <= 2 * lj.j1.phi_c_err;
    }
  }
  EXPECT_GE(fits2, draws - 2);
  EXPECT_GE(fits1, draws - 4);
  // Two standard errors cover ~95%; allow for the bootstrap's own scatter.
  EXPECT_GE(covered2, 0.8 * fits2);
  EXPECT_GE(covered_g, 0.8 * fits2);
  EXPECT_GE(covered1, 0.8 * fits1);
}

// Flow & Jam points of few seeds (8 a point, runs of 200 tau; the paper box
// has 2 - 18): phi_J1 from the counts of jams and the flow time, including
// the phi where no flow jammed, within an error that says how far it is.
TEST(Lines, FewJamsAPointGivePhiJ1WithinItsError) {
  const double phi_J1 = 0.60;
  double s2 = 0;
  int fits = 0, covered = 0;
  const int draws = 30;
  LineOptions o;
  o.bootstrap = 60;
  for (int d = 0; d < draws; ++d) {
    Random rng(mix_seed(77, static_cast<std::uint64_t>(d)));
    const PhaseLines l = fit_lines(flows_near_j1(rng, 0.05, 200), o);
    if (!l.j1.ok) continue;
    ++fits;
    s2 += (l.j1.phi_c - phi_J1) * (l.j1.phi_c - phi_J1);
    covered += std::abs(l.j1.phi_c - phi_J1) <= 2 * l.j1.phi_c_err;
  }
  EXPECT_GE(fits, draws - 4);
  EXPECT_LT(std::sqrt(s2 / fits), 0.004);  // the log-space fit of t_jam alone: 0.0057, its errors 0.028
  EXPECT_GE(covered, 0.75 * fits);
}

// The fit of few counts leans toward the lowest jam (bench/README.md "How
// honest phi_J1's error is": +0.0017 in this design before the bootstrap's
// bias correction, -0.0004 after, 200 draws).
TEST(Lines, PhiJ1IsNotPulledTowardTheLowestJam) {
  const double phi_J1 = 0.60;
  double bias = 0;
  int fits = 0;
  LineOptions o;
  o.bootstrap = 60;
  for (int d = 0; d < 80; ++d) {
    Random rng(mix_seed(78, static_cast<std::uint64_t>(d)));
    const PhaseLines l = fit_lines(flows_near_j1(rng, 0.05, 60), o);
    if (!l.j1.ok) continue;
    ++fits;
    bias += l.j1.phi_c - phi_J1;
  }
  ASSERT_GE(fits, 60);
  EXPECT_LT(std::abs(bias / fits), 0.001);
}

TEST(Random, PoissonCountsHaveTheirMeanAndVariance) {
  for (double mean : {0.3, 5.0, 100.0}) {
    Random rng(5);
    double sum = 0, sum2 = 0;
    const int n = 20000;
    for (int k = 0; k < n; ++k) {
      const double x = rng.poisson(mean);
      sum += x;
      sum2 += x * x;
    }
    const double m = sum / n, var = sum2 / n - m * m;
    EXPECT_NEAR(m, mean, 4 * std::sqrt(mean / n)) << mean;
    EXPECT_NEAR(var, mean, 0.05 * mean + 0.01) << mean;
  }
  Random a(9), b(9);
  for (int k = 0; k < 10; ++k) EXPECT_EQ(a.poisson(3.0), b.poisson(3.0));
  EXPECT_EQ(a.poisson(0.0), 0);
}

TEST(Lines, AnEstimateIsWrittenToFourDecimalsOrToItsErrorsFirstDigit) {
  EXPECT_EQ(estimate_text(0.6354, 0.004463), "0.6354 +- 0.0045");
  EXPECT_EQ(estimate_text(0.64252, 0.0006), "0.6425 +- 0.0006");
  EXPECT_EQ(estimate_text(0.64252, 0.00004), "0.64252 +- 0.00004");  // not "+- 0.0000"
  EXPECT_EQ(estimate_text(0.6, 0.0), "0.6000 +- 0.0000");
  EXPECT_EQ(estimate_text(0.77026, 0.092882, 2), "0.77 +- 0.09");  // an exponent
}

TEST(Lines, TooFewPointsAreReportedNotFitted) {
  std::vector<RunRecord> runs;
  for (double phi : {0.6, 0.61}) {
    RunRecord r = creep_run(phi, 1);
    r.regime = "flow";
    r.eta = 1e-3;
    r.v_s = 1;
    runs.push_back(r);
  }
  const PhaseLines l = fit_lines(runs);
  EXPECT_FALSE(l.j1.ok);
  EXPECT_FALSE(l.j2.ok);
  EXPECT_NE(l.j2.reason.find("too few points: 2"), std::string::npos) << l.j2.reason;
  EXPECT_FALSE(l.j3.ok);
}

TEST(Lines, ADivergenceBeyondTheLastFlowIsHeldThereWithTheBracketAsError) {
  // eta that would diverge only at 0.70, but nothing flows from 0.62 on:
  // phi_J2 (above which no steady flow is seen) is at most 0.62.
  Random rng(11);
  std::vector<RunRecord> runs;
  for (double phi : {0.56, 0.57, 0.58, 0.59, 0.60, 0.62, 0.64})
    for (long seed = 1; seed <= 6; ++seed) {
      RunRecord r = creep_run(phi, seed);
      if (phi < 0.61) {
        r.regime = "flow";
        r.eta = 1e-4 / (0.70 - phi) * (1 + 0.02 * gaussian(rng));
        r.v_s = 1;
        r.censored = true;
        r.t_end = 50;
      } else {
        r.regime = "slip_then_jam";
        r.t_jam = 1;
      }
      runs.push_back(r);
    }
  LineOptions o;
  o.bootstrap = 50;
  const PhaseLines l = fit_lines(runs, o);
  ASSERT_TRUE(l.j2.ok) << l.j2.reason;
  EXPECT_TRUE(l.j2.at_bound);
  EXPECT_FALSE(extrapolated(l.j2));
  EXPECT_NEAR(l.j2.phi_c, 0.62, 1e-3);
  EXPECT_GE(l.j2.phi_c_err, 0.01 - 1e-9);  // half the bracket 0.60 - 0.62
  ASSERT_TRUE(l.j2.bound);
  EXPECT_EQ(*l.j2.bound, 0.62);
}

// Jamming times that fall too slowly over the Flow & Jam points to show a
// divergence (exponentially, by 20% per 0.01): a free power law puts phi_J1
// further below them than they span and below every phi measured; that is
// reported as not located, with the fitted value and why, not as a line.
// (A divergence just below the data is a location: FittedLinesCover... .)
TEST(Lines, APhiJ1BelowEveryMeasuredPhiIsNotALocation) {
  std::vector<RunRecord> runs;
  for (double phi : {0.60, 0.61, 0.62, 0.63, 0.64, 0.65})
    for (long s = 1; s <= 6; ++s) {
      RunRecord r = creep_run(phi, s);
      if (s <= 4) {
        r.regime = "flow_then_jam";
        r.t_jam = 100 * std::exp(-(phi - 0.60) / 0.045) * (1 + 0.01 * s);
      } else {
        r.regime = "flow";
        r.censored = true;
        r.t_end = 100;
      }
      runs.push_back(r);
    }
  LineOptions o;
  o.bootstrap = 40;
  const PhaseLines l = fit_lines(runs, o);
  EXPECT_FALSE(l.j1.ok) << "phi_J1 " << l.j1.phi_c << " +- " << l.j1.phi_c_err;
  EXPECT_NE(l.j1.reason.find("below 0.5500 (the Flow & Jam points, from 0.6000"), std::string::npos) << l.j1.reason;
}

// G's isotropy: the largest |xi(theta)| of a modulus run's sweep, read from
// its stored outcome, and over a point the largest of its runs.
TEST(Points, GAnisotropyIsTheLargestDeviationOfAnyDirectionOfAnyRun) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("jamfarm_xi_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  Catalog c((dir / "c.db").string(), Catalog::Access::read_write);
  std::vector<TaskRecord> tasks(2);
  for (int k = 0; k < 2; ++k) {
    tasks[k].hash = "modulus-" + std::to_string(k);
    tasks[k].params = "{}";
    tasks[k].protocol = "modulus";
    tasks[k].packing_hash = "p" + std::to_string(k);
    tasks[k].phi = 0.66;
    tasks[k].sigma = 2e-3;
    tasks[k].mu = 0.1;
    tasks[k].seed = k + 1;
    tasks[k].status = "pending";
  }
  ASSERT_EQ(c.add_tasks(tasks), 2);
  const auto stored = c.tasks();
  const std::vector<std::vector<double>> xi{{0.01, -0.03, 0.02, 0.0}, {-0.05, 0.04, 0.01, 0.0}};
  for (int k = 0; k < 2; ++k) {
    c.start(stored[k].id, "test");
    c.finish(stored[k].id, {{"protocol", "modulus"}, {"regime", "slip_then_jam"}, {"G", 0.2}, {"xi", xi[k]}},
             nlohmann::json::object(), 1.0);
  }
  const auto runs = read_runs(c);
  ASSERT_EQ(runs.size(), 2u);
  for (const auto& r : runs) ASSERT_TRUE(r.G_anisotropy);
  EXPECT_DOUBLE_EQ(*runs[0].G_anisotropy + *runs[1].G_anisotropy, 0.03 + 0.05);
  const auto points = summarize_points(runs);
  ASSERT_EQ(points.size(), 1u);
  ASSERT_TRUE(points[0].G_anisotropy);
  EXPECT_DOUBLE_EQ(*points[0].G_anisotropy, 0.05);
  ASSERT_TRUE(points[0].G);
  EXPECT_DOUBLE_EQ(points[0].G->value, 0.2);
}

TEST(CensoredJammingTime, IsTheTimeAFlowLastsSoRunsThatNeverFlowedAreLeftOut) {
  // Four runs at one phi: two flows watched for 100 tau, one that flowed 50
  // tau and jammed, one that slipped and jammed at 3 tau without flowing.
  std::vector<RunRecord> runs(4, creep_run(0.64, 1));
  for (int k : {0, 1}) {
    runs[k].regime = "flow";
    runs[k].censored = true;
    runs[k].t_end = 100;
  }
  runs[2].regime = "flow_then_jam";
  runs[2].t_jam = 50;
  runs[3].regime = "slip_then_jam";
  runs[3].t_jam = 3;
  PointSummary p = summarize_point(runs);
  EXPECT_EQ(p.region, Region::flow_and_jam);
  EXPECT_DOUBLE_EQ(p.jam_fraction, 0.5);  // every jam counts for the region and the fraction
  ASSERT_TRUE(p.t_jam);
  EXPECT_DOUBLE_EQ(p.t_jam->value, 250.0);  // (100 + 100 + 50) / 1: the slip-and-jam run adds neither
  EXPECT_EQ(p.t_jam->n, 1);
  EXPECT_DOUBLE_EQ(p.naive_t_jam, 50.0);
  EXPECT_DOUBLE_EQ(p.flow_jam_fraction(), 1.0 / 3.0);
  // Without the flow that jammed: a Flow & Jam point with only a lower bound.
  runs.erase(runs.begin() + 2);
  p = summarize_point(runs);
  EXPECT_EQ(p.region, Region::flow_and_jam);
  EXPECT_FALSE(p.t_jam);
  EXPECT_DOUBLE_EQ(p.t_jam_lower_bound, 200.0);
}

// Flows at three phi whose jamming times follow a Weibull law of shape k
// (k = 1: the constant rate t_jam assumes), each watched for at most 3 of
// its phi's scales; runs that slip and jam without flowing, and flows at a
// phi where none jammed, say nothing of k.
std::vector<RunRecord> weibull_flows(double k, std::uint64_t seed) {
  Random rng(seed);
  std::vector<RunRecord> runs;
  for (auto [phi, scale] : {std::pair{0.64, 50.0}, std::pair{0.645, 20.0}, std::pair{0.65, 8.0}})
    for (long s = 1; s <= 60; ++s)
      runs.push_back(flow_watched_for_jam(phi, s, scale, 3 * scale, rng, 2e-3, k));
  RunRecord held = testing::synthetic_run("creep", 0.65, 99);
  held.regime = "slip_then_jam";
  held.t_jam = 3;
  runs.push_back(held);
  RunRecord never = testing::synthetic_run("creep", 0.63, 1);
  never.regime = "flow";
  never.censored = true;
  never.t_end = 1e4;
  runs.push_back(never);
  return runs;
}

TEST(JamTimeShape, ConstantRateJamsGiveShapeOneAndFallingRatesAShapeBelowIt) {
  const JamTimeShape one = jam_time_shape(weibull_flows(1.0, 3));
  ASSERT_TRUE(one.ok) << one.reason;
  EXPECT_EQ(one.points, 3);
  EXPECT_EQ(one.flows, 180);
  EXPECT_GT(one.jams, 120);
  EXPECT_LT(one.shape_lo, one.shape);
  EXPECT_GT(one.shape_hi, one.shape);
  EXPECT_NEAR(one.shape, 1.0, 3 * (one.shape_hi - one.shape_lo) / 2) << to_text(one);
  EXPECT_GT(one.p_exponential, 0.01) << to_text(one);
  // The flows that last jam less: the exponential is rejected.
  const JamTimeShape half = jam_time_shape(weibull_flows(0.5, 3));
  ASSERT_TRUE(half.ok) << half.reason;
  EXPECT_NEAR(half.shape, 0.5, 0.1) << to_text(half);
  EXPECT_LT(half.shape_hi, 0.7) << to_text(half);
  EXPECT_LT(half.p_exponential, 1e-4) << to_text(half);
  // Jams that wait for a time of their own.
  const JamTimeShape late = jam_time_shape(weibull_flows(2.0, 3));
  EXPECT_NEAR(late.shape, 2.0, 0.35) << to_text(late);
  EXPECT_LT(late.p_exponential, 1e-4) << to_text(late);
  // Too few jams: said, not fitted.
  std::vector<RunRecord> few = weibull_flows(1.0, 3);
  int kept = 0;
  std::erase_if(few, [&](const RunRecord& r) { return r.regime == "flow_then_jam" && ++kept > 4; });
  const JamTimeShape none = jam_time_shape(few);
  EXPECT_FALSE(none.ok);
  EXPECT_NE(none.reason.find("4 flows jammed (the shape needs 5)"), std::string::npos) << none.reason;
}

// Flows of `seeds` seeds at phi 0.60 - 0.64 (step 0.005), each watched for
// at most T, jamming after an exponential time of mean t_jam(phi).
template <class TJam>
std::vector<RunRecord> flows_with_t_jam(TJam t_jam, int seeds, double T, std::uint64_t seed) {
  Random rng(seed);
  std::vector<RunRecord> runs;
  for (int i = 0; i <= 8; ++i)
    for (long s = 1; s <= seeds; ++s) runs.push_back(flow_watched_for_jam(0.60 + 0.005 * i, s, t_jam(0.60 + 0.005 * i), T, rng));
  return runs;
}

TEST(JamRateDivergence, TellsADivergingTJamFromOneThatOnlyGrowsExponentially) {
  // t_jam = 0.05 (phi - 0.61)^-1.75, none below: long flows at 0.60 - 0.61
  // that never jam, where an exponential would have them jam.
  const auto diverging = [](double phi) { return phi > 0.61 ? 0.05 * std::pow(phi - 0.61, -1.75) : 1e300; };
  const JamRateDivergence d = fit_lines(flows_with_t_jam(diverging, 16, 2000, 5)).j1.divergence.value();
  ASSERT_TRUE(d.ok) << d.reason;
  EXPECT_EQ(d.points, 9);
  EXPECT_GT(d.deviance_lost, 10) << to_text(d);
  EXPECT_LT(d.p_no_divergence, 0.01) << to_text(d);
  EXPECT_EQ(to_text(d).find("not significant"), std::string::npos) << to_text(d);
  // t_jam = 10 e^{-(phi - 0.64) / 0.005}: no divergence; a power law runs
  // off to phi_J1 far below (its limit, the exponential), or fits about as
  // well with a steep exponent (shorter watches).
  const auto exponential = [](double phi) { return 10 * std::exp(-(phi - 0.64) / 0.005); };
  for (double T : {2000.0, 300.0}) {
    const JamRateDivergence e = fit_lines(flows_with_t_jam(exponential, 16, T, 5)).j1.divergence.value();
    ASSERT_TRUE(e.ok) << e.reason;
    EXPECT_NEAR(e.efold, 0.005, 0.001) << to_text(e);
    EXPECT_LT(e.deviance_lost, 3.84) << to_text(e);
    EXPECT_GT(e.p_no_divergence, 0.05) << to_text(e);
    if (e.power_law_found_none)
      EXPECT_NE(to_text(e).find("no divergence: the power law's fit finds none"), std::string::npos) << to_text(e);
    else
      EXPECT_NE(to_text(e).find("not significant at 95%"), std::string::npos) << to_text(e);
  }
  // Jams at one phi only: said, not tested.
  const auto one_phi = [](double phi) { return phi > 0.638 ? 5.0 : 1e300; };
  const JamRateDivergence one = fit_lines(flows_with_t_jam(one_phi, 8, 100, 5)).j1.divergence.value();
  EXPECT_FALSE(one.ok);
  EXPECT_NE(one.reason.find("flows jammed at 1 phi (the test needs 2)"), std::string::npos) << one.reason;
}

// Creep runs whose packings flow with probability Phi((phi_half - phi) /
// width): `per_phi` seeds at each phi of `phis`, drawn from rng.
std::vector<RunRecord> packings_that_flow(const std::vector<double>& phis, int per_phi, double phi_half, double width,
                                          Random& rng) {
  std::vector<RunRecord> runs;
  for (double phi : phis)
    for (long seed = 1; seed <= per_phi; ++seed) {
      RunRecord r = testing::synthetic_run("creep", phi, seed);
      const bool flows = rng.uniform() < 0.5 * std::erfc(-(phi_half - phi) / width / std::sqrt(2.0));
      r.regime = flows ? "flow" : "slip_then_jam";
      runs.push_back(r);
    }
  return runs;
}

// The flowing fraction's phi_half is where half the packings flow: drawn
// from a known law its 68% interval holds the truth in about 68% of 60
// campaigns; a clean step puts it between the step's two phi; without a phi
// where none flowed above the flows it is not located, and says why.
TEST(FlowingFraction, HalfThePackingsFlowAtPhiHalfWithinItsInterval) {
  std::vector<double> phis;
  for (double phi = 0.630; phi < 0.6505; phi += 0.002) phis.push_back(phi);
  Random rng(7);
  int covered = 0;
  const int campaigns = 60;
  for (int c = 0; c < campaigns; ++c) {
    const FlowingFraction f = flowing_fraction(summarize_points(packings_that_flow(phis, 6, 0.641, 0.003, rng)));
    ASSERT_TRUE(f.ok) << f.reason;
    EXPECT_LT(f.phi_lo, f.phi_half);
    EXPECT_GT(f.phi_hi, f.phi_half);
    EXPECT_LT(f.phi_hi - f.phi_lo, 0.006) << to_text(f);
    covered += f.phi_lo <= 0.641 && 0.641 <= f.phi_hi;
  }
  EXPECT_GE(covered, 0.5 * campaigns);
  EXPECT_LE(covered, 0.86 * campaigns);
  // A clean step: every packing flows up to 0.63, none from 0.632.
  std::vector<RunRecord> step;
  for (double phi : {0.62, 0.625, 0.63, 0.632, 0.64})
    for (long seed = 1; seed <= 4; ++seed) {
      RunRecord r = testing::synthetic_run("creep", phi, seed);
      r.regime = phi <= 0.63 ? "flow_then_jam" : "jam";
      step.push_back(r);
    }
  const FlowingFraction s = flowing_fraction(summarize_points(step));
  ASSERT_TRUE(s.ok) << s.reason;
  EXPECT_NEAR(s.phi_half, 0.631, 2e-4) << to_text(s);
  EXPECT_GT(s.phi_lo, 0.6295) << to_text(s);
  EXPECT_LT(s.phi_hi, 0.6335) << to_text(s);
  EXPECT_EQ(s.runs, 20);
  EXPECT_EQ(s.flowed, 12);
  // A step wider than the scan's margin: phi_half in its middle.
  std::vector<RunRecord> wide;
  for (double phi : {0.58, 0.65}) {
    RunRecord r = testing::synthetic_run("creep", phi, 1);
    r.regime = phi < 0.6 ? "flow" : "jam";
    wide.push_back(r);
  }
  const FlowingFraction w = flowing_fraction(summarize_points(wide));
  ASSERT_TRUE(w.ok) << w.reason;
  EXPECT_NEAR(w.phi_half, 0.615, 1e-3) << to_text(w);
  // Flows up to the top of what was run.
  std::erase_if(step, [](const RunRecord& r) { return r.phi > 0.63; });
  const FlowingFraction top = flowing_fraction(summarize_points(step));
  EXPECT_FALSE(top.ok);
  EXPECT_NE(top.reason.find("packings flow up to the highest phi run (0.6300)"), std::string::npos) << top.reason;
}

TEST(WatchWindow, AFlowThatJamsAfterTheWatchTimeIsAFlowCensoredThere) {
  std::vector<RunRecord> runs(6, creep_run(0.64, 1));
  runs[0].regime = "flow";  // watched 400 tau, never jammed
  runs[0].censored = true;
  runs[0].t_end = 400;
  runs[1].regime = "flow_then_jam";  // jammed at 300 tau: a flow at 200
  runs[1].t_jam = 300;
  runs[1].t_end = 310;
  runs[1].Z = 5.9;
  runs[1].Z_flowing = 5.3;
  runs[2].regime = "flow_then_jam";  // jammed at 50 tau: as it was
  runs[2].t_jam = 50;
  runs[2].t_end = 260;
  runs[3].regime = "slip_then_jam";  // stopped at 3 tau: as it was
  runs[3].t_jam = 3;
  runs[3].t_end = 13;
  runs[4].regime = "slip_then_jam";  // stopped only at 250 tau: nothing to say at 200
  runs[4].t_jam = 250;
  runs[4].t_end = 260;
  runs[5].protocol = "cycle";  // other protocols untouched
  runs[5].t_end = 900;
  const WatchedRuns w = watched_for(runs, 200);
  ASSERT_EQ(w.runs.size(), 5u);
  EXPECT_EQ(w.counts.shortened, 4);
  EXPECT_EQ(w.counts.jams_censored, 1);
  EXPECT_EQ(w.counts.left_out, 1);
  EXPECT_EQ(w.runs[0].t_end, 200);
  EXPECT_EQ(w.runs[1].regime, "flow");
  EXPECT_TRUE(w.runs[1].censored);
  EXPECT_FALSE(w.runs[1].t_jam);
  EXPECT_EQ(w.runs[1].t_end, 200);
  EXPECT_EQ(w.runs[1].Z, 5.3);  // the flow's, not the jammed state's
  EXPECT_EQ(w.runs[2].regime, "flow_then_jam");
  EXPECT_EQ(*w.runs[2].t_jam, 50);
  EXPECT_EQ(*w.runs[3].t_jam, 3);
  EXPECT_EQ(w.runs[4].protocol, "cycle");
  EXPECT_EQ(w.runs[4].t_end, 900);
  // The point: t_jam = (200 + 200 + 50) / 1 jam.
  const PointSummary p = summarize_point(w.runs);
  ASSERT_TRUE(p.t_jam);
  EXPECT_DOUBLE_EQ(p.t_jam->value, 450.0);
  EXPECT_THROW(watched_for(runs, 0), std::invalid_argument);
}

TEST(WatchWindow, LongRunsWatchedForTGiveTheRunsOfTMaxT) {
  // The same draws watched for 4000 tau and cut at 500, or run for 500.
  Random a(11), b(11);
  const std::vector<RunRecord> long_runs = flows_near_j1(a, 5e-2, 4000), short_runs = flows_near_j1(b, 5e-2, 500);
  const WatchedRuns w = watched_for(long_runs, 500);
  ASSERT_EQ(w.runs.size(), short_runs.size());
  EXPECT_GT(w.counts.jams_censored, 0);
  for (std::size_t k = 0; k < w.runs.size(); ++k) {
    EXPECT_EQ(w.runs[k].regime, short_runs[k].regime) << k;
    EXPECT_EQ(w.runs[k].t_jam, short_runs[k].t_jam) << k;
    if (!w.runs[k].t_jam) {
      EXPECT_EQ(w.runs[k].t_end, short_runs[k].t_end) << k;
    }
  }
  // At a constant jamming rate the line does not move with the watch time
  // (beyond its errors).
  LineOptions o;
  o.bootstrap = 50;
  const LineFit all = fit_lines(long_runs, o).j1, cut = fit_lines(w.runs, o).j1;
  ASSERT_TRUE(all.ok) << all.reason;
  ASSERT_TRUE(cut.ok) << cut.reason;
  EXPECT_NEAR(all.phi_c, cut.phi_c, 2 * std::hypot(all.phi_c_err, cut.phi_c_err));
}

// A stress cycle still moving at the end of its rest at sigma = 0 (the
// demo box: the unloaded packing unjams and the plate drifts through it) has
// no residual: counted, and left out of Delta L.
// So has one that came to rest unjammed (fewer than 3 contacts per grain:
// the demo box's 0.04 - 2.3 after a cycle, its plate anywhere on a loose
// packing, Delta L -0.57 to +1.65 D): counted apart, and left out.
TEST(Points, CyclesThatNeverCameToRestAreCountedButGiveNoDeltaL) {
  std::vector<RunRecord> runs;
  for (long s = 1; s <= 4; ++s) {
    RunRecord r = testing::synthetic_run("cycle", 0.63, s);
    r.slip = s == 3 ? -0.7 : s == 4 ? -0.3 : 0.1 * s;  // the drift of the one not at rest, the unjammed one's
    r.at_rest = s != 3;
    if (s == 4) r.Z = 1.2;
    runs.push_back(r);
  }
  const PointSummary p = summarize_point(runs);
  EXPECT_EQ(p.cycle_runs, 4);
  EXPECT_EQ(p.cycles_not_at_rest, 1);
  EXPECT_EQ(p.cycles_unjammed, 1);
  ASSERT_TRUE(p.slip);
  EXPECT_EQ(p.slip->n, 2);
  EXPECT_NEAR(p.slip->value, 0.15, 1e-12);
}

// A creep run that jammed under sigma and unjammed when unloaded (the demo
// box below 0.635: Z 0.01 - 0.9 at rest after the unload test) is counted;
// its regime stays what the residual said; catalogs without the field count none.
TEST(Points, JamsThatUnjamWhenUnloadedAreCounted) {
  std::vector<RunRecord> runs(3, creep_run(0.62, 1));
  for (auto& r : runs) {
    r.regime = "slip_then_jam";
    r.t_jam = 2;
  }
  runs[0].unloaded_Z = 0.4;  // jammed by the stress alone
  runs[1].unloaded_Z = 5.6;  // still a solid
  const PointSummary p = summarize_point(runs);
  EXPECT_EQ(p.slip_then_jam, 3);
  EXPECT_EQ(p.unjammed_on_unload, 1);
}

// Delta L vanished at every phi where a cycle came to rest jammed, and
// below them the unloaded packings unjam (the demo box): phi_J3 has nothing
// to fit, and says that it lies at or below the lowest such phi.
TEST(Lines, PhiJ3WhereDeltaLVanishedEverywhereItWasMeasuredIsBoundedFromAbove) {
  std::vector<RunRecord> runs;
  for (double phi : {0.62, 0.63, 0.64, 0.65})
    for (long s = 1; s <= 4; ++s) {
      RunRecord r = testing::synthetic_run("cycle", phi, s);
      r.slip = phi < 0.625 ? -0.3 : 0.002;
      if (phi < 0.625) r.Z = 1.0;  // came to rest unjammed
      runs.push_back(r);
    }
  const PhaseLines l = fit_lines(runs);
  EXPECT_FALSE(l.j3.ok);
  EXPECT_NE(l.j3.reason.find("at every phi where a cycle came to rest jammed, from 0.6300: phi_J3 lies at or below it; "
                             "below it, where the packing does not flow, 4 cycles came to rest unjammed and 0 did not "
                             "come to rest"),
            std::string::npos)
      << l.j3.reason;
}

// Above the lowest phi where Delta L vanished, a point whose mean over its
// seeds lies within one standard error of the tolerance has vanished too: it
// does not lift phi_J3's bound (seen: the demo box at sigma 1e-3, 0.0103 +-
// 0.0060 D at 0.68 above 0.0018 D at 0.67). One run there, whose error is
// only a placeholder, and a mean clearly above the tolerance still count as
// slip. A bootstrap replica that draws the ambiguous point's larger seeds
// has no bracket, and is not counted as a location.
TEST(Lines, AMeanAtTheResolutionAboveWhereDeltaLVanishedDoesNotLiftPhiJ3sBound) {
  auto campaign = [](std::vector<double> top) {
    std::vector<RunRecord> runs;
    for (int k = 0; k <= 9; ++k) {
      const double phi = 0.60 + 0.005 * k;
      for (long s = 1; s <= 4; ++s) {
        RunRecord r = testing::synthetic_run("cycle", phi, s);
        r.slip = 100 * std::pow(0.65 - phi, 1.5) * (1 + 0.05 * (s - 2.5));
        runs.push_back(r);
      }
    }
    for (long s = 1; s <= 4; ++s) {
      RunRecord r = testing::synthetic_run("cycle", 0.65, s);
      r.slip = 0.002;
      runs.push_back(r);
    }
    for (std::size_t s = 0; s < top.size(); ++s) {
      RunRecord r = testing::synthetic_run("cycle", 0.66, static_cast<long>(s) + 1);
      r.slip = top[s];
      runs.push_back(r);
    }
    LineOptions o;
    o.bootstrap = 40;
    return fit_lines(runs, o).j3;
  };
  const LineFit at_resolution = campaign({0.004, 0.008, 0.016, 0.020});  // 0.012 +- 0.0037 D
  ASSERT_TRUE(at_resolution.ok) << at_resolution.reason;
  ASSERT_TRUE(at_resolution.bound);
  EXPECT_EQ(*at_resolution.bound, 0.65);
  EXPECT_LE(at_resolution.phi_c, 0.65 + 1e-12);
  EXPECT_EQ(at_resolution.points, 10);
  // Replicas whose draws at 0.66 slip again have no bracket: extrapolations
  // beyond the data, not locations; the rest give the bracket's half-width.
  EXPECT_LT(at_resolution.bootstrap_ok, 40);
  EXPECT_GE(at_resolution.bootstrap_ok, 20);
  EXPECT_NEAR(at_resolution.phi_c_err, 0.0025, 1e-3);

  for (const auto& top : {std::vector<double>{0.012}, std::vector<double>{0.029, 0.030, 0.031, 0.030}}) {
    const LineFit slips = campaign(top);
    EXPECT_FALSE(slips.bound && *slips.bound == 0.65) << top.size() << " runs at 0.66";
    EXPECT_EQ(slips.points, 11) << top.size() << " runs at 0.66";
  }

  // A vanished cycle below every slipping phi is one cycle's scatter, not
  // the line: a mean at the resolution above it, and below where Delta L
  // vanishes above the slipping phi, is slip, a point of the fit.
  std::vector<RunRecord> runs;
  for (double phi : {0.59, 0.60, 0.61, 0.62, 0.63, 0.64, 0.65})
    for (long s = 1; s <= 4; ++s) {
      RunRecord r = testing::synthetic_run("cycle", phi, s);
      r.slip = phi == 0.59 || phi == 0.65 ? 0.002 : phi == 0.63 ? 0.001 + 0.004 * s : 100 * std::pow(0.65 - phi, 1.5);
      runs.push_back(r);
    }
  const LineFit low_scatter = fit_lines(runs).j3;
  EXPECT_EQ(low_scatter.points, 5) << low_scatter.reason;  // 0.60 - 0.64, 0.63 (0.011 +- 0.0026 D) among them
  ASSERT_TRUE(low_scatter.bound);
  EXPECT_EQ(*low_scatter.bound, 0.65);
}

TEST(Points, AnEstimateCountsItsRunsAndOneRunHasOnlyAPlaceholderError) {
  // One jammed run: Z's error is |Z| (a weight for the fits, not a spread);
  // three: the standard error of the mean.
  RunRecord one = creep_run(0.64, 1);
  one.regime = "flow_then_jam";
  one.t_jam = 5.0;
  one.Z = 6.0;
  PointSummary p = summarize_point({one});
  ASSERT_TRUE(p.Z_jammed);
  EXPECT_EQ(p.Z_jammed->n, 1);
  EXPECT_DOUBLE_EQ(p.Z_jammed->error, 6.0);
  ASSERT_TRUE(p.t_jam);
  EXPECT_EQ(p.t_jam->n, 1);
  std::vector<RunRecord> three(3, one);
  three[1].Z = 5.0;
  three[2].Z = 7.0;
  p = summarize_point(three);
  EXPECT_EQ(p.Z_jammed->n, 3);
  EXPECT_DOUBLE_EQ(p.Z_jammed->value, 6.0);
  EXPECT_NEAR(p.Z_jammed->error, 1.0 / std::sqrt(3.0), 1e-12);
}

TEST(PooledSpread, APointsFewRunsGetTheSpreadBetweenSeedsOfItsNeighbours) {
  // Relative spreads (std / mean between seeds) of 20% at the neighbours; the
  // middle point's two runs agree (own error 0), the last point has one run.
  auto mean = [](double value, double relative_std, int n) {
    return Estimate{value, value * relative_std / std::sqrt(static_cast<double>(n)), n};
  };
  const std::vector<Estimate> m = {mean(1.0, 0.2, 4), mean(2.0, 0.2, 4), mean(3.0, 0.0, 2), mean(4.0, 0.2, 4),
                                   Estimate{5.0, 5.0, 1}};
  const std::vector<double> e = pooled_errors(m, 2);
  // Pooled over 3 + 3 + 1 + 3 degrees of freedom: variance 0.04 * 9 / 10.
  EXPECT_NEAR(e[2], 3.0 * std::sqrt(0.04 * 9 / 10) / std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(e[4], 5.0 * std::sqrt(0.04 * 3 / 4), 1e-12);  // its window: points 2, 3, 4 (1 + 3 dof)
  EXPECT_NEAR(e[0], 1.0 * std::sqrt(0.04 * 6 / 7) / 2.0, 1e-12);  // points 0, 1, 2 (3 + 3 + 1)
  // No point of two runs in reach: the point keeps its own error.
  const std::vector<Estimate> lone = {Estimate{5.0, 5.0, 1}};
  EXPECT_EQ(pooled_errors(lone, 2)[0], 5.0);
}

// The spread of eta between seeds grows towards phi_J2 (5% far, 25% near, as
// in the paper box), and the points nearest the line have two or three seeds.
// Their own standard errors come from two or three values: two that happen to
// agree make a point the fit leans on. With the spread pooled over
// neighbouring points the fit is closer to the truth (measured here: rms
// error of phi_J2 0.0020 against 0.0026 with the points' own errors, of gamma
// 0.11 against 0.15), chi2/dof is ~1 (median 0.86; 1.64 with their own) and
// two bootstrap errors still cover the truth.
TEST(Lines, FewSeedsNearTheLineGiveAFitWithChi2NearOneAndHonestErrors) {
  const double phi_J2 = 0.625, gamma = 0.75, B = 2e-4;
  const std::vector<double> phis = {0.57, 0.58, 0.59, 0.60, 0.605, 0.61, 0.613, 0.616, 0.619, 0.622};
  const int draws = 30;
  std::vector<double> chi2;
  int fits = 0, own_fits = 0, covered = 0, covered_g = 0;
  double phi_se = 0, phi_se_own = 0, gamma_se = 0, gamma_se_own = 0;  // squared errors, over the draws both fit
  LineOptions o;
  o.bootstrap = 60;
  for (int d = 0; d < draws; ++d) {
    Random rng(mix_seed(23, static_cast<std::uint64_t>(d)));
    std::vector<RunRecord> runs;
    for (double phi : phis) {
      const double spread = 0.05 + 0.20 * (phi - 0.57) / (0.622 - 0.57);
      const long seeds = phi > 0.61 ? 2 + (d + static_cast<int>(phi * 1000)) % 2 : 4;
      for (long s = 1; s <= seeds; ++s) {
        RunRecord r = creep_run(phi, s);
        r.regime = "flow";
        r.eta = B * std::pow(phi_J2 - phi, -gamma) * std::exp(spread * gaussian(rng));
        r.v_s = r.sigma * 8 / *r.eta;
        r.t_end = 1e9;
        r.censored = true;
        runs.push_back(r);
      }
    }
    const PhaseLines l = fit_lines(runs, o);
    if (!l.j2.ok) continue;
    ++fits;
    chi2.push_back(l.j2.chi2_dof);
    covered += std::abs(l.j2.phi_c - phi_J2) <= 2 * l.j2.phi_c_err;
    covered_g += std::abs(l.j2.exponent - gamma) <= 2 * l.j2.exponent_err;
    // The same points, each with its own standard error.
    FitData own;
    for (const PointSummary& p : summarize_points(runs)) {
      own.phi.push_back(p.phi);
      own.y.push_back(p.eta->value);
      own.err.push_back(std::max(p.eta->error, 1e-3 * p.eta->value));
    }
    const PowerLaw f = fit_power_law(own, CriticalSide::above_data);
    if (!f.ok) continue;
    ++own_fits;
    phi_se += std::pow(l.j2.phi_c - phi_J2, 2);
    phi_se_own += std::pow(f.phi_c - phi_J2, 2);
    gamma_se += std::pow(l.j2.exponent - gamma, 2);
    gamma_se_own += std::pow(-f.exponent - gamma, 2);
  }
  ASSERT_GE(fits, draws - 2);
  ASSERT_GE(own_fits, draws / 2);
  EXPECT_LT(phi_se, 0.8 * phi_se_own);
  EXPECT_LT(gamma_se, 0.8 * gamma_se_own);
  std::sort(chi2.begin(), chi2.end());
  EXPECT_LT(chi2[chi2.size() / 2], 1.3);
  EXPECT_GE(covered, 0.8 * fits);
  EXPECT_GE(covered_g, 0.8 * fits);
}

// Stress cycles only (no creep runs: every point counts for Delta L), four
// seeds a point with 20% log-normal scatter between them.
std::vector<RunRecord> cycles(const std::vector<double>& phis, double (*delta_l)(double), std::uint64_t seed) {
  Random rng(seed);
  std::vector<RunRecord> runs;
  for (double phi : phis)
    for (long s = 1; s <= 4; ++s) {
      RunRecord r = testing::synthetic_run("cycle", phi, s);
      r.slip = delta_l(phi) * std::exp(0.2 * gaussian(rng));
      runs.push_back(r);
    }
  return runs;
}

// The SI's phi_J3 at high sigma: Delta L falls steeply while the packing
// slips (here 1e3 (0.65 - phi)^1.6, gone at 0.65), then plastic deformation
// keeps it above zero (a floor falling slowly): the crossover, the inflection
// of log Delta L, is at 0.65. The cubic of log Delta L puts it 0.007 - 0.011
// low for this sharp crossover (measured on the noiseless curve); a cubic of
// Delta L itself would put it at 0.666. A Delta L that only falls
// exponentially (the paper box's, 2026-12-17) has no crossover: not located.
TEST(Lines, PhiJ3IsTheInflectionOfLogDeltaLWhereSlipGivesWayToPlasticity) {
  std::vector<double> phis;
  for (int k = 0; k <= 12; ++k) phis.push_back(0.62 + 0.005 * k);
  LineOptions o;
  o.bootstrap = 60;
  const PhaseLines crossover = fit_lines(cycles(phis, [](double phi) {
    return 1e3 * std::pow(std::max(0.65 - phi, 0.0), 1.6) + 0.05 * std::exp(-(phi - 0.60) / 0.1);
  }, 5), o);
  ASSERT_TRUE(crossover.j3.ok) << crossover.j3.reason;
  EXPECT_EQ(crossover.j3.method, FitMethod::inflection);
  EXPECT_NEAR(crossover.j3.phi_c, 0.65, 0.015);
  EXPECT_GT(crossover.j3.phi_c_err, 0);

  const PhaseLines exponential =
      fit_lines(cycles(phis, [](double phi) { return 2.5 * std::exp(-(phi - 0.6425) / 0.0075); }, 6), o);
  EXPECT_FALSE(exponential.j3.ok);
  EXPECT_NE(exponential.j3.reason.find("falls exponentially"), std::string::npos) << exponential.j3.reason;
  EXPECT_NE(exponential.j3.reason.find("e-fold per 0.007"), std::string::npos) << exponential.j3.reason;
  // Plastic throughout (the stress campaign at 5e-3: 0.39 - 0.59 D over
  // 0.6693 - 0.6774): flat, and the crossover, if any, lies below them.
  const PhaseLines plastic =
      fit_lines(cycles({0.669, 0.670, 0.671, 0.672, 0.673, 0.674, 0.675, 0.676, 0.677}, [](double) { return 0.5; }, 7), o);
  EXPECT_FALSE(plastic.j3.ok);
  EXPECT_NE(plastic.j3.reason.find("Delta L is flat over the 9 cycle points"), std::string::npos) << plastic.j3.reason;
  EXPECT_NE(plastic.j3.reason.find("lies below 0.6690, the lowest"), std::string::npos) << plastic.j3.reason;
}

TEST(Export, SmallRealCatalogGivesEveryFileAndNonEmptyImages) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("jamfarm_export_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string db = (dir / "c.db").string();
  {
    Catalog c(db, Catalog::Access::read_write);
    const auto spec = parse_campaign(nlohmann::json::parse(R"({
      "name": "tiny-export", "geometry": {"lx": 5, "ly": 5, "lz": 3},
      "preparation": {"plates": {"kind": "lattice"}},
      "phi_calibration": {"mode": "fixed", "dV": -3.0},
      "protocols": {"creep": {"T_max": 3, "min_flow_time": 1}, "cycle": {"rate": 2e-3, "relax_max": 2}},
      "axes": {"phi": [0.56, 0.6, 0.64, 0.68], "sigma": [2e-3], "mu": [0.1], "seeds": 2}})"), "spec");
    FarmOptions o;
    o.code_version = "test";
    ASSERT_EQ(run_campaign(spec, c, o).failed, 0);
  }
  Catalog c(db, Catalog::Access::read_only);
  ExportOptions o;
  o.lines.bootstrap = 20;
  const ExportReport r = export_phase_diagram(c, (dir / "out").string(), o);
  for (const char* f : {"phase_diagram.csv", "phase_diagram.json", "points.csv", "missing.txt",
                        "phase_diagram_mu0.1.png", "phase_diagram_mu0.1.svg", "structure_sigma0.002_mu0.1.png",
                        "time_courses_sigma0.002_mu0.1.png", "time_courses_sigma0.002_mu0.1.svg",
                        "run_sigma0.002_mu0.1.png"}) {
    const fs::path p = dir / "out" / f;
    ASSERT_TRUE(fs::exists(p)) << p;
    EXPECT_GT(fs::file_size(p), 100u) << p;
  }
  std::ifstream png(dir / "out" / "phase_diagram_mu0.1.png", std::ios::binary);
  char magic[8];
  png.read(magic, 8);
  EXPECT_EQ(std::string(magic + 1, 3), "PNG");
  // Fig. 2's points: a mean over one run is drawn without a bar, never with
  // its placeholder error |value|; every other bar is a spread, smaller than Z.
  int rows = 0;
  for (const char* state : {"_flowing.dat", "_jammed.dat"}) {
    std::ifstream dat(dir / "out" / (std::string("structure_sigma0.002_mu0.1") + state));
    double phi, z, z_err, pr, pr_err;
    std::string g, g_err;
    while (dat >> phi >> z >> z_err >> pr >> pr_err >> g >> g_err) {
      ++rows;
      EXPECT_LT(z_err, 0.5 * z) << state << " phi " << phi;
      EXPECT_LT(pr_err, 0.5 * pr) << state << " phi " << phi;
    }
  }
  EXPECT_GT(rows, 0);
  // Four points cannot locate phi_J1: the export says so instead of drawing it.
  EXPECT_FALSE(r.missing.empty());
  EXPECT_EQ(r.points.size(), 4u);
  // The same catalog as if its creep runs had been watched for 1.5 of their 3 tau.
  ExportOptions half = o;
  half.plots = false;
  half.watch_time = 1.5;
  const ExportReport w = export_phase_diagram(c, (dir / "watched").string(), half);
  EXPECT_GT(w.watched.shortened, 0);
  const auto js = nlohmann::json::parse(std::ifstream(dir / "watched" / "phase_diagram.json"));
  ASSERT_FALSE(js.empty());
  for (const auto& row : js) {
    EXPECT_EQ(row.value("watch_time", 0.0), 1.5);
    EXPECT_TRUE(row.contains("phi_J2_flowing_fraction"));  // beside the eta fit, located or not
    ASSERT_TRUE(row.contains("phi_J3_pressure_cusp"));     // beside the Delta L fit, located or not
    EXPECT_TRUE(row["phi_J3_pressure_cusp"]["ok"] || row["phi_J3_pressure_cusp"].contains("reason"));
  }
  std::ifstream csv(dir / "watched" / "phase_diagram.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_NE(header.find(",phi_J2_half,phi_J2_half_err_below,phi_J2_half_err_above,flowing_width,phi_J3_cusp,phi_J3_cusp_err"),
            std::string::npos)
      << header;
  // Every row has the header's fields (a text field with a comma, such as
  // "power law, held at the bracket", is quoted).
  auto fields = [](const std::string& line) {
    int n = 1;
    bool quoted = false;
    for (char ch : line) {
      if (ch == '"') quoted = !quoted;
      n += ch == ',' && !quoted;
    }
    return n;
  };
  for (std::string row; std::getline(csv, row);) EXPECT_EQ(fields(row), fields(header)) << row;
}

TEST(Export, EmptyCatalogSaysWhatIsMissing) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("jamfarm_empty_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string db = (dir / "e.db").string();
  { Catalog c(db, Catalog::Access::read_write); }
  Catalog c(db, Catalog::Access::read_only);
  try {
    export_phase_diagram(c, (dir / "out").string());
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no finished runs"), std::string::npos) << e.what();
  }
}

// A catalog of `spec` run on the synthetic engine, named after `name`.
std::string synthetic_catalog(const std::string& name, const nlohmann::json& spec) {
  const std::string db = testing::temp_db(name);
  Catalog c(db, Catalog::Access::read_write);
  testing::SyntheticExecutor synthetic;
  FarmOptions o;
  o.executor = &synthetic;
  o.threads = 1;
  run_campaign(parse_campaign(spec, name + ".json"), c, o);
  return db;
}

TEST(Export, SeriesWithoutColumnsGiveAClearErrorAndTheTablesStillExport) {
  // The synthetic engine stores no time series: the figures that draw them
  // cannot be made, and the export says why and how to get the tables.
  Catalog c(synthetic_catalog("export_no_series", testing::tiny_spec()), Catalog::Access::read_only);
  const std::string out = testing::temp_path("export_no_series", "");
  try {
    export_phase_diagram(c, out);
    FAIL() << "series without columns were drawn";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("--no-plots"), std::string::npos) << e.what();
  }
  ExportOptions tables_only;
  tables_only.plots = false;
  EXPECT_FALSE(export_phase_diagram(c, out, tables_only).points.empty());
}

TEST(Export, AlphaHeldIsWrittenUnderPhiJ1OnlyWhenAsked) {
  // Flows that jam: the synthetic phi_J1 is 0.600 (alpha 1.75), phi_J2 0.620.
  nlohmann::json spec = testing::tiny_spec();
  spec["axes"]["phi"] = {0.603, 0.606, 0.61, 0.615, 0.619};
  spec["axes"]["seeds"] = 4;
  spec["protocols"]["creep"]["T_max"] = 200;
  Catalog c(synthetic_catalog("export_alpha_held", spec), Catalog::Access::read_only);
  ExportOptions o;
  o.plots = false;
  o.lines.bootstrap = 4;
  const std::string plain = testing::temp_path("export_alpha_held_plain", "");
  export_phase_diagram(c, plain, o);
  o.lines.alpha_held = 1.75;
  const std::string held = testing::temp_path("export_alpha_held", "");
  const ExportReport r = export_phase_diagram(c, held, o);
  const auto without = nlohmann::json::parse(std::ifstream(fs::path(plain) / "phase_diagram.json"));
  const auto with = nlohmann::json::parse(std::ifstream(fs::path(held) / "phase_diagram.json"));
  ASSERT_EQ(with.size(), r.lines.size());
  int jammed = 0;
  for (std::size_t k = 0; k < with.size(); ++k) {
    EXPECT_FALSE(without[k]["phi_J1"].contains("alpha_held"));
    const bool flows_jammed = !r.lines[k].j1.data.phi.empty();
    ASSERT_EQ(with[k]["phi_J1"].contains("alpha_held"), flows_jammed) << with[k].dump();
    if (!flows_jammed) continue;
    ++jammed;
    const auto& h = with[k]["phi_J1"]["alpha_held"];
    ASSERT_TRUE(h.at("ok").get<bool>()) << h.dump();
    EXPECT_EQ(h.at("alpha").get<double>(), 1.75);
    EXPECT_LT(h.at("phi").get<double>(), 0.603);  // below every jam
    EXPECT_NEAR(h.at("phi").get<double>(), 0.600, 0.002);  // the truth's own alpha: its phi_J1 (0.6006 seen)
    EXPECT_GT(h.at("p").get<double>(), 0.05);              // and admitted (p 0.59 seen)
    EXPECT_DOUBLE_EQ(h.at("p").get<double>(), p_chi2_one_dof(h.at("deviance_above_free").get<double>()));
  }
  EXPECT_GT(jammed, 0);
}

}  // namespace
}  // namespace jamfarm
