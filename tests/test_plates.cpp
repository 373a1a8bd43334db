// The set-up of the gap: random rough plates and the grains' size dispersity.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>

#include "engine/engine.hpp"
#include "engine/grain_sizes.hpp"
#include "engine/plates.hpp"
#include "engine/preparation.hpp"

namespace jamfarm {
namespace {

TEST(GrainSizes, QuantilesHaveNumberMeanOneAndTheStatedSpread) {
  GrainSizes u;
  u.kind = GrainSizes::Kind::uniform;
  u.width = 0.1;
  const auto d = u.diameters(1000);
  EXPECT_NEAR(std::accumulate(d.begin(), d.end(), 0.0) / 1000, 1.0, 1e-12);
  EXPECT_GT(*std::min_element(d.begin(), d.end()), 0.9);
  EXPECT_LT(*std::max_element(d.begin(), d.end()), 1.1);
  EXPECT_NEAR(u.volume(1000) / (1000 * std::numbers::pi / 6), 1.0 + 0.01, 1e-4);  // <d^3> = 1 + w^2

  GrainSizes b;
  b.kind = GrainSizes::Kind::bidisperse;
  b.ratio = 1.4;
  b.fraction = 0.5;
  const auto e = b.diameters(100);
  EXPECT_NEAR(std::accumulate(e.begin(), e.end(), 0.0) / 100, 1.0, 1e-12);
  EXPECT_NEAR(e.back() / e.front(), 1.4, 1e-12);
  EXPECT_EQ(std::count(e.begin(), e.end(), e.back()), 50);

  GrainSizes bad = u;
  bad.width = 0.6;
  EXPECT_THROW(bad.check(), std::invalid_argument);
  EXPECT_THROW(grain_sizes_kind_from_string("lognormal"), std::invalid_argument);
}

TEST(GrainSizes, GrainsForPhiIsTheClosestCount) {
  const Box box{6, 6, 4, false};
  GrainSizes u;
  u.kind = GrainSizes::Kind::uniform;
  u.width = 0.2;
  for (double phi : {0.55, 0.62, 0.64}) {
    const std::size_t n = grains_for_phi(box, phi, -2.0, u);
    const double miss = std::abs(phi_of_grains(box, n, -2.0, u) - phi);
    EXPECT_LE(miss, std::abs(phi_of_grains(box, n + 1, -2.0, u) - phi));
    EXPECT_LE(miss, std::abs(phi_of_grains(box, n - 1, -2.0, u) - phi));
  }
  EXPECT_EQ(grains_for_phi(box, 0.6), static_cast<std::size_t>(std::lround(0.6 * 144 / (std::numbers::pi / 6))));
}

TEST(Preparation, PolydisperseGrainsCarryTheirMassesAndReachThePhi) {
  const Box box{6, 6, 4, false};
  PreparationSpec spec;
  spec.plates.kind = PlateSpec::Kind::lattice;
  spec.sizes.kind = GrainSizes::Kind::uniform;
  spec.sizes.width = 0.15;
  const std::size_t n = grains_for_phi(box, 0.58, 0, spec.sizes);
  const PreparedPacking p = prepare_packing(box, n, paper_model(0.1), spec, 5);
  ASSERT_EQ(p.scene.grains.size(), n);
  std::vector<double> d = p.scene.grains.diameter;
  for (std::size_t i = 0; i < n; ++i) EXPECT_NEAR(p.scene.grains.mass[i], std::pow(d[i], 3), 1e-12);
  std::sort(d.begin(), d.end());
  EXPECT_EQ(d, spec.sizes.diameters(n));  // every quantile once, inflated exactly to its size
  EXPECT_NEAR(p.scene.nominal_phi(), phi_of_grains(box, n, 0, spec.sizes), 1e-12);
  EXPECT_LT(p.max_overlap, 0.01);
  // Which grain is large is the seed's choice.
  const PreparedPacking q = prepare_packing(box, n, paper_model(0.1), spec, 6);
  EXPECT_NE(p.scene.grains.diameter, q.scene.grains.diameter);
}

TEST(RandomPlates, DenseDisorderedSlabsWithinTheirThicknessSameForTheSameSeed) {
  const Box box{6, 6, 6, false};
  PlateSpec spec;
  spec.kind = PlateSpec::Kind::random;
  spec.thickness = 1.0;
  const PlatePair a = make_random_plates(box, -0.5, 6.5, spec, 7);
  const PlatePair b = make_random_plates(box, -0.5, 6.5, spec, 7);
  const PlatePair c = make_random_plates(box, -0.5, 6.5, spec, 8);
  EXPECT_EQ(a.bottom.x, b.bottom.x);
  EXPECT_EQ(a.top.x, b.top.x);
  EXPECT_NE(a.bottom.x, c.bottom.x);
  for (const auto& [plate, centre] : {std::pair{&a.bottom, -0.5}, std::pair{&a.top, 6.5}}) {
    // A slab 1 D thick of a packing at phi 0.64 holds 6 phi / pi grains per D^2.
    const double per_area = static_cast<double>(plate->size()) / box.area();
    EXPECT_NEAR(per_area, 6 * 0.64 / std::numbers::pi, 0.2);
    double zmin = 1e9, zmax = -1e9, zsum = 0;
    for (const Vec3& x : plate->x) {
      zmin = std::min(zmin, x.z());
      zmax = std::max(zmax, x.z());
      zsum += x.z();
      EXPECT_GE(x.x(), 0);
      EXPECT_LT(x.x(), box.lx);
    }
    EXPECT_GE(zmin, centre - 0.5);
    EXPECT_LT(zmax, centre + 0.5);
    EXPECT_GT(zmax - zmin, 0.9);  // rough: the slab's full thickness
    EXPECT_NEAR(zsum / static_cast<double>(plate->size()), centre, 0.1);
  }
  // No square lattice: the nearest-neighbour distances in the plane spread.
  std::vector<double> nearest;
  for (std::size_t i = 0; i < a.bottom.size(); ++i) {
    double best = 1e9;
    for (std::size_t j = 0; j < a.bottom.size(); ++j)
      if (i != j) best = std::min(best, box.nearest_image(a.bottom.x[i] - a.bottom.x[j]).head<2>().norm());
    nearest.push_back(best);
  }
  const auto [lo, hi] = std::minmax_element(nearest.begin(), nearest.end());
  EXPECT_GT(*hi - *lo, 0.3);
  spec.thickness = 5;
  EXPECT_THROW(make_random_plates(box, -0.5, 6.5, spec, 7), std::invalid_argument);
}

TEST(RandomPlates, AShearedPackingBetweenThemKeepsEveryGrainInTheGap) {
  const Box box{6, 6, 4, false};
  PreparationSpec spec;
  spec.plates.kind = PlateSpec::Kind::random;
  // Well below the jamming of this gap (random plates protrude into it).
  const PreparedPacking p = prepare_packing(box, grains_for_phi(box, 0.50), paper_model(0.1), spec, 3);
  EXPECT_EQ(p.pressure, 0.0);
  Engine e(p.scene);
  e.set_applied_stress({2e-3, 0});
  e.run(20000);  // 2 tau of flow: no grain escapes (EngineError otherwise)
  EXPECT_GT(e.plate_displacement().x(), 0.5);
  for (std::size_t i = 0; i < e.grain_count(); ++i) {
    EXPECT_GT(e.position(i).z(), -1.0);
    EXPECT_LT(e.position(i).z(), box.lz + 1.0);
  }
}

}  // namespace
}  // namespace jamfarm
