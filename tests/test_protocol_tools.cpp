// The statistics and structure tools the protocols use.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>

#include "test_scenes.hpp"
#include "engine/preparation.hpp"
#include "engine/random.hpp"
#include "protocols/protocol.hpp"
#include "protocols/block_average.hpp"
#include "protocols/bond_order.hpp"
#include "protocols/phi_calibration.hpp"
#include "protocols/time_series.hpp"

namespace jamfarm {
namespace {

std::vector<double> ar1(std::size_t n, double rho, std::uint64_t seed) {
  Random rng(seed);
  std::vector<double> x(n);
  double v = 0;
  for (auto& s : x) {
    // Sum of uniforms: roughly Gaussian, unit variance.
    double g = 0;
    for (int k = 0; k < 12; ++k) g += rng.uniform();
    v = rho * v + std::sqrt(1 - rho * rho) * (g - 6.0);
    s = v;
  }
  return x;
}

TEST(BlockAverage, UncorrelatedSamplesGiveTheNaiveError) {
  const auto x = ar1(1 << 14, 0.0, 1);
  const BlockAverage b = block_average(x);
  const double naive = 1.0 / std::sqrt(static_cast<double>(x.size()));
  EXPECT_TRUE(b.reliable);
  EXPECT_NEAR(b.error, naive, 0.3 * naive);
  EXPECT_LT(std::abs(b.mean), 4 * naive);
}

TEST(BlockAverage, CorrelatedSamplesGiveTheLargerTrueError) {
  // AR(1) with rho: the error of the mean grows by sqrt((1 + rho) / (1 - rho)).
  const double rho = 0.9;
  const auto x = ar1(1 << 15, rho, 2);
  const BlockAverage b = block_average(x);
  const double truth = std::sqrt((1 + rho) / (1 - rho) / static_cast<double>(x.size()));
  EXPECT_NEAR(b.error, truth, 0.35 * truth);
}

TEST(BlockAverage, MeanVelocityIsTheNetDisplacementOverTime) {
  std::vector<double> x;
  for (int k = 0; k <= 100; ++k) x.push_back(2.0 * k * 0.01 + 0.001 * std::sin(k));
  const BlockAverage v = mean_velocity(x, 0.01);
  EXPECT_NEAR(v.mean, (x.back() - x.front()) / 1.0, 1e-12);
}

TEST(Decimated, KeepsABoundedEvenlySpacedSeries) {
  Decimated<int> d(64);
  for (int k = 0; k < 100000; ++k) d.push(k);
  EXPECT_LE(d.samples().size(), 64u);
  EXPECT_GE(d.samples().size(), 32u);
  for (std::size_t k = 0; k < d.samples().size(); ++k)
    EXPECT_EQ(d.samples()[k], static_cast<int>(k * d.stride()));
}

TEST(BondOrder, CrystalAndDisorder) {
  // FCC with nearest-neighbour distance 1: Q6 = 0.575.
  Scene fcc;
  const int cells = 4;
  const double a = std::sqrt(2.0);
  fcc.box = Box{cells * a, cells * a, cells * a, true};
  for (int i = 0; i < cells; ++i)
    for (int j = 0; j < cells; ++j)
      for (int k = 0; k < cells; ++k)
        for (const Vec3& b : {Vec3(0, 0, 0), Vec3(0.5, 0.5, 0), Vec3(0.5, 0, 0.5), Vec3(0, 0.5, 0.5)})
          fcc.grains.add((Vec3(i, j, k) + b) * a);
  const BondOrder o = bond_order_q6(fcc);
  EXPECT_EQ(o.bonds, fcc.grains.size() * 6);  // 12 neighbours, each bond once
  EXPECT_NEAR(o.q6, 0.5745, 1e-3);
  // A prepared (disordered) packing is far from it.
  const Box box{6, 6, 4, false};
  const Scene p = prepare_packing(box, grains_for_phi(box, 0.6), paper_model(0.1), testing::lattice_plates(), 2).scene;
  EXPECT_LT(bond_order_q6(p).q6, 0.2);
}

// FCC of nearest-neighbour distance 1 filling z in [z0, z0 + layers * sqrt2).
void add_fcc(Scene& s, int cells_xy, int cells_z, double z0) {
  const double a = std::sqrt(2.0);
  for (int i = 0; i < cells_xy; ++i)
    for (int j = 0; j < cells_xy; ++j)
      for (int k = 0; k < cells_z; ++k)
        for (const Vec3& b : {Vec3(0, 0, 0), Vec3(0.5, 0.5, 0), Vec3(0.5, 0, 0.5), Vec3(0, 0.5, 0.5)})
          s.grains.add((Vec3(i, j, k) + b) * a + Vec3(0, 0, z0));
}

TEST(LocalOrder, CrystalIsSolidLikeAndAPreparedPackingIsNot) {
  Scene fcc;
  const double a = std::sqrt(2.0);
  fcc.box = Box{4 * a, 4 * a, 4 * a, true};
  add_fcc(fcc, 4, 4, 0);
  const LocalOrder o = local_order(fcc, 4);
  EXPECT_EQ(o.solid_fraction, 1.0);
  EXPECT_EQ(o.max_layer_solid, 1.0);
  const Box box{6, 6, 4, false};
  const Scene p = prepare_packing(box, grains_for_phi(box, 0.6), paper_model(0.1), testing::lattice_plates(), 2).scene;
  EXPECT_LT(local_order(p, 4).solid_fraction, 0.05);
}

TEST(LocalOrder, ACrystalGrownFromOneWallShowsInItsLayersNotInTheGlobalQ6) {
  // A gap of 6 layers: two close-packed planes at the bottom, a random packing above.
  const double a = std::sqrt(2.0);
  const Box box{4 * a, 4 * a, 6, false};
  Scene s = prepare_packing(box, grains_for_phi(box, 0.55), paper_model(0.1), testing::lattice_plates(), 4).scene;
  Scene mixed;
  mixed.box = box;
  add_fcc(mixed, 4, 1, 0.5);  // two square planes, 0.5 and 1.2 D above the bottom face
  for (std::size_t i = 0; i < s.grains.size(); ++i)
    if (s.grains.x[i].z() > 2.6) mixed.grains.add(s.grains.x[i]);
  const LocalOrder o = local_order(mixed, 6);
  EXPECT_GT(o.max_layer_solid, 0.5);      // the bottom layers are crystalline
  EXPECT_LT(bond_order_q6(mixed).q6, 0.25);  // which the global Q6 misses
}

TEST(PhiCalibration, FindsTheLargestUnjammedPackingAndSolvesForDv) {
  const Box box{5, 5, 3, false};
  CalibrationSpec spec;
  spec.seeds = {1};
  spec.criterion = CalibrationSpec::Criterion::all_seeds;
  const Calibration c = calibrate_phi(box, paper_model(0.1), testing::lattice_plates(), spec);
  // phi(N_max) = phi_rcp by construction (SI Eq. S1).
  EXPECT_NEAR(phi_of_grains(box, c.n_max, c.dV), spec.phi_rcp, 1e-12);
  bool saw_max_unjammed = false, saw_next_jammed = false;
  for (const auto& p : c.probes) {
    if (p.n == c.n_max && !p.jammed) saw_max_unjammed = true;
    if (p.n == c.n_max + 1 && p.jammed) saw_next_jammed = true;
  }
  EXPECT_TRUE(saw_max_unjammed);
  EXPECT_TRUE(saw_next_jammed);
  EXPECT_GT(c.phi_nominal_max, 0.58);
}

TEST(PhiCalibration, SeedsInParallelGiveTheSerialResult) {
  const Box box{5, 5, 3, false};
  for (auto criterion : {CalibrationSpec::Criterion::all_seeds, CalibrationSpec::Criterion::median}) {
    CalibrationSpec spec;
    spec.seeds = {1, 2, 3};
    spec.criterion = criterion;
    omp_set_num_threads(1);
    const Calibration serial = calibrate_phi(box, paper_model(0.1), testing::lattice_plates(), spec);
    omp_set_num_threads(3);
    const Calibration parallel = calibrate_phi(box, paper_model(0.1), testing::lattice_plates(), spec);
    EXPECT_EQ(serial.n_max, parallel.n_max);
    EXPECT_EQ(serial.dV, parallel.dV);
    EXPECT_EQ(serial.seed_n_max, parallel.seed_n_max);
    ASSERT_EQ(serial.probes.size(), parallel.probes.size());
    for (std::size_t k = 0; k < serial.probes.size(); ++k) {
      EXPECT_EQ(serial.probes[k].n, parallel.probes[k].n);
      EXPECT_EQ(serial.probes[k].seed, parallel.probes[k].seed);
      EXPECT_EQ(serial.probes[k].jammed, parallel.probes[k].jammed);
      EXPECT_EQ(serial.probes[k].max_pressure, parallel.probes[k].max_pressure);
    }
  }
}

TEST(PhiCalibration, TheMedianCriterionTakesTheMiddleSeedAndAllSeedsTheSmallest) {
  const Box box{5, 5, 3, false};
  CalibrationSpec spec;
  spec.seeds = {1, 2, 3};
  const Calibration median = calibrate_phi(box, paper_model(0.1), testing::lattice_plates(), spec);
  ASSERT_EQ(median.seed_n_max.size(), 3u);
  std::vector<std::size_t> sorted = median.seed_n_max;
  std::sort(sorted.begin(), sorted.end());
  EXPECT_EQ(median.n_max, sorted[1]);
  // Each seed's N_max is its own largest unjammed N.
  for (std::size_t k = 0; k < 3; ++k) {
    bool unjammed = false, next_jammed = false;
    for (const auto& p : median.probes) {
      if (p.seed != spec.seeds[k]) continue;
      if (p.n == median.seed_n_max[k] && !p.jammed) unjammed = true;
      if (p.n == median.seed_n_max[k] + 1 && p.jammed) next_jammed = true;
    }
    EXPECT_TRUE(unjammed && next_jammed) << "seed " << spec.seeds[k];
  }
  spec.criterion = CalibrationSpec::Criterion::all_seeds;
  const Calibration all = calibrate_phi(box, paper_model(0.1), testing::lattice_plates(), spec);
  EXPECT_EQ(all.n_max, sorted[0]);
  EXPECT_GE(median.dV, all.dV);  // a larger N_max, a smaller volume open to the grains
}

TEST(PhiCalibration, ABoxTheEngineRefusesIsThatErrorNotAJammedPacking) {
  // Only "these grains cannot be packed" reads as jammed; a box too thin for
  // the neighbour cells says so, from whichever of the parallel seeds.
  const Box thin{6, 6, 2.5, true};
  for (auto criterion : {CalibrationSpec::Criterion::all_seeds, CalibrationSpec::Criterion::median}) {
    CalibrationSpec spec;
    spec.seeds = {1, 2};
    spec.criterion = criterion;
    omp_set_num_threads(2);
    try {
      calibrate_phi(thin, paper_model(0.1), PreparationSpec{}, spec);
      FAIL() << "calibrated a box the engine cannot hold";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("neighbour cells"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace jamfarm

namespace jamfarm {
namespace {

TEST(Protocol, NamesRoundTripAndAnUnknownOneIsAnErrorNotADefault) {
  for (Protocol p : {Protocol::creep, Protocol::cycle, Protocol::modulus})
    EXPECT_EQ(protocol_from_string(to_string(p)), p);
  try {
    protocol_from_string("shake");
    FAIL() << "an unknown protocol was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("\"shake\" (expected one of creep, cycle, modulus)"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace jamfarm
