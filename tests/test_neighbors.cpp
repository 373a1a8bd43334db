// The neighbour list changes how fast forces are found, never which.
#include <gtest/gtest.h>

#include "engine/engine.hpp"
#include "engine/preparation.hpp"
#include "test_scenes.hpp"

namespace jamfarm {
namespace {

// A small sheared packing between rough plates, shared by the tests below.
const Scene& sheared_packing() {
  static const Scene s = [] {
    Box box{6, 6, 4, false};
    PreparationSpec spec;
    spec.kinetic_threshold = 1e-4;  // need not be fully at rest: it is sheared next
    Scene sc = prepare_packing(box, grains_for_phi(box, 0.60), paper_model(0.3), spec, 3).scene;
    Engine e(sc);
    e.set_applied_stress({2e-3, 0});
    e.run(2000);  // flowing, with sliding contacts and tangential history
    return e.scene();
  }();
  return s;
}

double max_difference(const Engine& a, const Engine& b) {
  double d = 0;
  for (std::size_t i = 0; i < a.grain_count(); ++i)  // positions are wrapped at different rebuilds
    d = std::max(d, a.box().nearest_image(a.position(i) - b.position(i)).norm());
  return d;
}

TEST(NeighborList, SkinAndRebuildsDoNotChangeTheTrajectory) {
  EngineOptions thin, thick, every;
  thin.skin = 0.15;
  thick.skin = 0.8;
  every.skin = 0.4;
  Engine a(sheared_packing(), thin), b(sheared_packing(), thick), c(sheared_packing(), every);
  for (Engine* e : {&a, &b, &c}) e->set_applied_stress({2e-3, 0});
  for (int s = 0; s < 500; ++s) {
    a.step();
    b.step();
    c.force_neighbor_rebuild();
    c.step();
  }
  EXPECT_GT(a.timers().rebuilds, 2 * b.timers().rebuilds);
  EXPECT_EQ(c.timers().rebuilds, 501);
  // Different rebuild times re-wrap positions and reorder the sums at the
  // level of round-off (1e-16), which the flow amplifies over 500 steps; any
  // missed or spurious contact would show up as a difference of order 1e-3.
  EXPECT_LT(max_difference(a, b), 1e-9);
  EXPECT_LT(max_difference(a, c), 1e-9);
  EXPECT_NEAR(a.plate_displacement().x(), b.plate_displacement().x(), 1e-9);
}

TEST(NeighborList, HistorySurvivesRebuildsAndSceneRoundTrip) {
  const Scene& s = sheared_packing();
  ASSERT_GT(s.history.size(), 10u);  // frictional contacts with stored springs
  // A new engine from the snapshot continues exactly like the original would
  // (up to the rebuild at construction): the springs were carried.
  Engine e(s);
  const Scene again = e.scene();
  ASSERT_EQ(again.history.size(), s.history.size());
  for (std::size_t k = 0; k < s.history.size(); ++k) {
    EXPECT_EQ(again.history[k].i, s.history[k].i);
    EXPECT_EQ(again.history[k].j, s.history[k].j);
    EXPECT_EQ(again.history[k].u_t, s.history[k].u_t);
  }
}

TEST(NeighborList, SmallPeriodicBoxIsRejectedClearly) {
  Scene s = testing::periodic_box(2.5, paper_model(0.1));
  s.grains.add(Vec3(1, 1, 1));
  try {
    Engine e(s);
    FAIL() << "a box of fewer than 3 cells must be rejected";
  } catch (const std::invalid_argument& err) {
    EXPECT_NE(std::string(err.what()).find("fewer than 3 neighbour cells"), std::string::npos) << err.what();
  }
}

TEST(NeighborList, SpatialOrderIsOnlyAnOptimisation) {
  EngineOptions sorted, unsorted;
  unsorted.sort_every = 0;
  Engine a(sheared_packing(), sorted), b(sheared_packing(), unsorted);
  for (Engine* e : {&a, &b}) {
    e->set_applied_stress({2e-3, 0});
    e->run(300);
  }
  EXPECT_LT(max_difference(a, b), 1e-9);
}

}  // namespace
}  // namespace jamfarm
