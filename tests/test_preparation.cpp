// The preparation protocol.
#include <gtest/gtest.h>

#include "test_scenes.hpp"
#include "engine/engine.hpp"
#include "engine/preparation.hpp"

namespace jamfarm {
namespace {

TEST(Preparation, ReachesThePhiAtRest) {
  const Box box{6, 6, 4, false};
  const double phi = 0.58;
  const std::size_t n = grains_for_phi(box, phi);
  const PreparedPacking p = prepare_packing(box, n, paper_model(0.1), testing::lattice_plates(), 42);
  EXPECT_EQ(p.scene.grains.size(), n);
  EXPECT_NEAR(p.scene.nominal_phi(), phi, 0.5 / (box.volume() / (3.14159 / 6)));  // N is an integer
  double k = 0;
  for (const auto& v : p.scene.grains.v) k += 0.5 * v.squaredNorm();
  EXPECT_LT(k / n, 1e-10);  // the kinetic energy vanished
  for (double d : p.scene.grains.diameter) EXPECT_EQ(d, 1.0);
  EXPECT_EQ(p.scene.model.mu, 0.1);  // friction on afterwards
  EXPECT_TRUE(p.scene.history.empty());  // and no frictional contact yet
  EXPECT_LT(p.max_overlap, 0.01);
}

TEST(Preparation, SameSeedSamePacking) {
  const Box box{6, 6, 4, false};
  PreparationSpec quick = testing::lattice_plates();
  quick.inflation_time = 0.5;
  quick.kinetic_threshold = 10;  // determinism, not rest, is tested here
  const auto a = prepare_packing(box, 100, paper_model(0.1), quick, 9);
  const auto b = prepare_packing(box, 100, paper_model(0.1), quick, 9);
  const auto c = prepare_packing(box, 100, paper_model(0.1), quick, 10);
  EXPECT_EQ(a.scene.grains.x, b.scene.grains.x);
  EXPECT_NE(a.scene.grains.x, c.scene.grains.x);
}

TEST(Preparation, FrictionDuringInflationJamsLooserPackings) {
  // Friction during inflation blocks rearrangements: the same grains jam
  // (finite pressure, contacts) where the frictionless protocol leaves them
  // loose. This is why phi_J3 depends on the protocol.
  const Box box{6, 6, 4, false};
  const std::size_t n = grains_for_phi(box, 0.60);
  PreparationSpec frictional = testing::lattice_plates();
  frictional.variant = PreparationSpec::Variant::friction;
  frictional.max_final_overlap = 0.1;
  const auto with = prepare_packing(box, n, paper_model(0.5), frictional, 4);
  const auto without = prepare_packing(box, n, paper_model(0.5), testing::lattice_plates(), 4);
  EXPECT_EQ(with.scene.model.mu, 0.5);
  EXPECT_GT(with.pressure, 0.0);
  EXPECT_GT(with.contact_number, 1.0);
  EXPECT_FALSE(with.scene.history.empty());  // its frictional springs are kept
  EXPECT_EQ(without.pressure, 0.0);
  EXPECT_TRUE(without.scene.history.empty());
}

TEST(Preparation, ABulkBoxReportsTheVirialPressureOfItsContacts) {
  // Without plates there is no plate force: the pressure of a box periodic in
  // z is (1/3V) sum kn delta |r| (kn/D), so a bulk packing can be told jammed.
  Scene s = testing::periodic_box(6.0, paper_model(0.0));
  s.grains.add(Vec3(5.7, 3.0, 3.0));
  s.grains.add(s.box.wrap(Vec3(5.7 + 0.99, 3.0, 3.0)));  // overlap 0.01 D across the boundary
  Engine e(s);
  e.run(1);
  const Observables o = e.observables();
  ASSERT_GT(o.max_overlap, 0.009);
  EXPECT_NEAR(o.pressure, o.max_overlap * (1.0 - o.max_overlap) / (3.0 * s.box.volume()), 1e-12);

  // The protocol in a bulk box: a loose packing relaxes to no pressure, a dense one keeps it.
  const Box bulk{6, 6, 6, true};
  const auto loose = prepare_packing(bulk, grains_for_phi(bulk, 0.55), paper_model(0.1), PreparationSpec{}, 3);
  const auto dense = prepare_packing(bulk, grains_for_phi(bulk, 0.68), paper_model(0.1), PreparationSpec{}, 3);
  EXPECT_LT(loose.pressure, 1e-9);
  EXPECT_GT(dense.pressure, 1e-4);
  EXPECT_GT(dense.contact_number, 5.5);  // frictionless, above isostatic 6 less the rattlers
}

TEST(Preparation, UnreachablePhiIsAClearError) {
  const Box box{6, 6, 4, false};
  try {
    prepare_packing(box, grains_for_phi(box, 0.80), paper_model(0.1), testing::lattice_plates(), 1);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("above the densest packing"), std::string::npos) << e.what();
    EXPECT_TRUE(grains_do_not_fit(e.what())) << e.what();
  }
  EXPECT_THROW(preparation_variant_from_string("shake"), std::invalid_argument);
}

// A packing that has not come to rest when its relaxation time is up fails
// as such, not as grains that do not fit: the phi may pack with more time or
// another seed (seen: one seed of the paper box at calibrated phi 0.6419,
// still moving after 60 tau, K_t per grain 1.9e-7).
TEST(Preparation, APackingStillMovingIsNotAPhiThatDoesNotFit) {
  const Box box{6, 6, 4, false};
  PreparationSpec hurried = testing::lattice_plates();
  hurried.max_relax_time = 0.05;
  try {
    prepare_packing(box, grains_for_phi(box, 0.58), paper_model(0.1), hurried, 42);
    FAIL();
  } catch (const PackingNotMade& e) {
    EXPECT_NE(std::string(e.what()).find("still moves after 0.05 tau"), std::string::npos) << e.what();
    EXPECT_FALSE(grains_do_not_fit(e.what())) << e.what();
  }
}

}  // namespace
}  // namespace jamfarm
