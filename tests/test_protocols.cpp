// The run protocols on small packings (6 x 6 x 4 D, ~150-190 grains).
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "test_scenes.hpp"
#include "engine/preparation.hpp"
#include "protocols/creep.hpp"
#include "protocols/shear_modulus.hpp"
#include "protocols/stress_cycle.hpp"

namespace jamfarm {
namespace {

const Box kBox{6, 6, 4, false};

// Packings by (nominal phi, mu), prepared once per test binary.
const Scene& packing(double phi, double mu) {
  static std::map<std::pair<double, double>, Scene> cache;
  auto key = std::make_pair(phi, mu);
  auto it = cache.find(key);
  if (it == cache.end())
    it = cache.emplace(key, prepare_packing(kBox, grains_for_phi(kBox, phi), paper_model(mu), testing::lattice_plates(), 7).scene).first;
  return it->second;
}

CreepSpec creep(double sigma, double t_max) {
  CreepSpec s;
  s.sigma = sigma;
  s.stop.t_max = t_max;
  return s;
}

TEST(Creep, LoosePackingFlowsSteadily) {
  const RunOutcome o = run_creep(packing(0.60, 0.1), creep(2e-3, 10));
  EXPECT_EQ(o.regime, Regime::flow) << o.stop_reason;
  ASSERT_TRUE(o.v_s && o.v_s_err && o.eta);
  EXPECT_GT(*o.v_s, 1.0);
  EXPECT_LT(*o.v_s_err, 0.05 * *o.v_s);  // steady: resolved to a few percent
  EXPECT_NEAR(*o.eta, o.sigma / (*o.v_s / o.h), 1e-12);
  EXPECT_TRUE(o.censored);
  EXPECT_FALSE(o.t_jam);
  EXPECT_GT(o.averages.sliding, 0.5);  // a dynamic flow: most contacts slide (SI Fig. S12)
  EXPECT_FALSE(o.ordered);
  EXPECT_FALSE(o.series.empty());
}

TEST(Creep, DensePackingRespondsElasticallyAndStopsEarly) {
  // Far above jamming for this stress: the packing deforms as a solid.
  const double t_max = 50;
  const RunOutcome o = run_creep(packing(0.68, 0.3), creep(2e-4, t_max));
  EXPECT_EQ(o.regime, Regime::jam) << o.stop_reason;
  EXPECT_EQ(o.stop_reason, "jammed");
  ASSERT_TRUE(o.t_jam && o.displacement && o.residual);
  EXPECT_LT(*o.displacement, 0.01);          // elastic: a tiny strain
  // It springs back: the residual (1.6e-3 D, hysteresis that round-off-level
  // changes of the trajectory move by as much) is well inside slip_tolerance.
  EXPECT_LT(std::abs(*o.residual), 0.25 * CreepSpec{}.slip_tolerance);
  // Unloaded, it is still a solid: its contact number at rest says so.
  ASSERT_TRUE(o.unloaded_Z);
  EXPECT_GT(*o.unloaded_Z, 4.0);
  EXPECT_FALSE(o.censored);
  EXPECT_FALSE(o.v_s);                       // no steady flow to report
  // The stopping rule: far fewer steps than running to T_max.
  EXPECT_LT(o.steps, 0.3 * t_max / 1e-4);
  EXPECT_GT(o.averages.Z, 4.0);
  EXPECT_GT(o.averages.P, 0.0);
  EXPECT_LT(o.averages.sliding, 0.05);  // jammed: contacts stick
}

TEST(Creep, StoppingEarlyGivesTheOutcomeOfRunningToTmax) {
  // The stopping rule against the run it replaces (bench/stopping_rules.cpp
  // does this on more packings): same regime, same t_jam, same displacement.
  const double t_max = 8;
  const RunOutcome early = run_creep(packing(0.68, 0.3), creep(2e-4, t_max));
  CreepSpec s = creep(2e-4, t_max);
  s.stop.run_to_t_max = true;
  const RunOutcome full = run_creep(packing(0.68, 0.3), s);
  EXPECT_EQ(full.stop_reason, "t_max");
  EXPECT_EQ(full.regime, early.regime);
  ASSERT_TRUE(early.t_jam && full.t_jam);
  EXPECT_EQ(*full.t_jam, *early.t_jam);
  EXPECT_EQ(*full.displacement, *early.displacement);
  EXPECT_LT(early.steps, full.steps / 2);
}

TEST(Creep, AShorterWatchIsTheStartOfALongerOne) {
  // T_max only says when to stop: a jam before it is the same jam, at the
  // same time, in a run watched twice as long (the adaptive-vs-grid bench
  // rules out grids by the longer twins of their runs on this).
  CreepSpec shorter = creep(2e-4, 8);
  shorter.stop.watch_for_jam = true;
  CreepSpec longer = shorter;
  longer.stop.t_max = 16;
  const RunOutcome a = run_creep(packing(0.68, 0.3), shorter);
  const RunOutcome b = run_creep(packing(0.68, 0.3), longer);
  ASSERT_TRUE(a.t_jam && b.t_jam);
  EXPECT_LT(*a.t_jam, 8);
  EXPECT_EQ(a.regime, b.regime);
  EXPECT_EQ(*a.t_jam, *b.t_jam);
  EXPECT_EQ(*a.displacement, *b.displacement);
  EXPECT_EQ(a.steps, b.steps);
}

TEST(Creep, RunCutAtTmaxIsCensored) {
  CreepSpec s = creep(2e-3, 2.0);
  s.stop.watch_for_jam = true;
  const RunOutcome o = run_creep(packing(0.60, 0.1), s);
  EXPECT_EQ(o.stop_reason, "t_max");
  EXPECT_TRUE(o.censored);
  EXPECT_NEAR(o.t_end, 2.0, 1e-9);
  EXPECT_NEAR(o.sim_time, 2.0, 1e-9);
  EXPECT_EQ(o.steps, 20000);
}

TEST(Creep, DecoupledPlateIsARunawayNotAFlow) {
  // A dilute gas barely touches the plate: under a step load the plate
  // accelerates until dt no longer resolves it.
  const Scene gas = prepare_packing(kBox, grains_for_phi(kBox, 0.15), paper_model(0.1), testing::lattice_plates(), 3).scene;
  CreepSpec s = creep(2e-3, 20);
  s.ramp_time = 0;
  const RunOutcome o = run_creep(gas, s);
  EXPECT_EQ(o.regime, Regime::runaway);
  ASSERT_TRUE(o.runaway_time);
  EXPECT_GT(*o.runaway_time, 0.0);
  EXPECT_FALSE(o.v_s);
}

TEST(StressCycle, SlipVanishesAboveJammingOnly) {
  CycleSpec s;
  s.sigma = 2e-4;
  s.rate = 1e-4;
  const RunOutcome dense = run_stress_cycle(packing(0.68, 0.3), s);
  const RunOutcome loose = run_stress_cycle(packing(0.60, 0.3), s);
  ASSERT_TRUE(dense.slip && loose.slip);
  // "Zero" as the regimes count it (slip_tolerance, 0.01 D): the dense
  // packing's residual is 1e-3 D of hysteresis, which round-off-level changes
  // of the trajectory move by as much; the loose one slips by D's.
  EXPECT_LT(std::abs(*dense.slip), CreepSpec{}.slip_tolerance);
  EXPECT_GT(*loose.slip, 0.1);
  EXPECT_EQ(dense.stop_reason, "cycle done");
  // The curve goes up to sigma and back.
  double peak = 0;
  for (const auto& [sig, x] : dense.cycle_curve) peak = std::max(peak, sig);
  EXPECT_NEAR(peak, s.sigma, 0.02 * s.sigma);
  EXPECT_NEAR(dense.cycle_curve.back().first, 0.0, 1e-12);
}

TEST(ShearModulus, PositiveAndNearlyIsotropic) {
  ModulusSpec s;
  s.creep = creep(2e-4, 30);
  s.n_theta = 8;
  const RunOutcome o = run_shear_modulus(packing(0.68, 0.3), s);
  EXPECT_EQ(o.regime, Regime::jam);
  ASSERT_TRUE(o.G);
  EXPECT_GT(*o.G, 0.0);
  ASSERT_EQ(o.xi.size(), 8u);
  for (double xi : o.xi) EXPECT_LT(std::abs(xi), 0.1);  // the paper finds |xi| < 4%
  // The response follows the perturbation's direction: a closed loop.
  for (std::size_t k = 0; k < o.theta.size(); ++k) {
    const double along = o.response[k].first * std::cos(o.theta[k]) + o.response[k].second * std::sin(o.theta[k]);
    EXPECT_GT(along, 0.0);
  }
}

TEST(ShearModulus, FlowingPackingHasNoModulus) {
  ModulusSpec s;
  s.creep = creep(2e-3, 6);
  const RunOutcome o = run_shear_modulus(packing(0.60, 0.1), s);
  EXPECT_EQ(o.regime, Regime::flow);
  ASSERT_TRUE(o.G);
  EXPECT_EQ(*o.G, 0.0);
}

}  // namespace
}  // namespace jamfarm
