// A numerical blow-up ends the run with an error saying what, where and when.
#include <gtest/gtest.h>

#include "engine/engine.hpp"
#include "test_scenes.hpp"

namespace jamfarm {
namespace {

using testing::periodic_box;

TEST(BlowUp, DeepOverlapIsReportedWithBothGrains) {
  Scene s = periodic_box(6.0, paper_model(0.1));
  s.grains.add(Vec3(2, 2, 2));
  s.grains.add(Vec3(2.6, 2, 2));  // overlap 0.4 D
  try {
    Engine e(s);
    FAIL();
  } catch (const EngineError& err) {
    EXPECT_EQ(err.kind, EngineError::Kind::overlap);
    const std::string w = err.what();
    EXPECT_NE(w.find("grain 0 and grain 1"), std::string::npos) << w;
    EXPECT_NE(w.find("at step 0"), std::string::npos) << w;
  }
}

TEST(BlowUp, GrainTooFastForTheTimestep) {
  Scene s = periodic_box(6.0, paper_model(0.1));
  s.grains.add(Vec3(2, 2, 2));
  s.grains.v[0] = Vec3(800, 0, 0);  // 0.08 D per step at dt = 1e-4
  Engine e(s);
  try {
    e.step();
    FAIL();
  } catch (const EngineError& err) {
    EXPECT_EQ(err.kind, EngineError::Kind::too_fast);
    EXPECT_EQ(err.step, 1);
    EXPECT_NE(std::string(err.what()).find("grain 0 moves at 800"), std::string::npos) << err.what();
  }
}

TEST(BlowUp, NonFiniteVelocityIsNeverSilent) {
  // A grain of absurdly small mass touching another: its acceleration
  // overflows to infinity in one step. Even with the speed and overlap limits
  // switched off the engine stops instead of carrying NaN on.
  Scene s = periodic_box(6.0, paper_model(0.1));
  s.grains.add(Vec3(2, 2, 2), 1.0, 1e-300);
  s.grains.add(Vec3(2.99, 2, 2));
  EngineOptions loose;
  loose.max_overlap = 1e100;
  loose.max_step_displacement = 1e100;
  Engine e(s, loose);
  try {
    for (int k = 0; k < 10; ++k) e.step();
    FAIL() << "the trajectory must blow up";
  } catch (const EngineError& err) {
    EXPECT_EQ(err.kind, EngineError::Kind::not_finite) << err.what();
    EXPECT_NE(std::string(err.what()).find("grain 0"), std::string::npos) << err.what();
  }
}

TEST(BlowUp, RunawayPlateIsNamed) {
  // A plate with nothing to hold it, driven hard, accelerates past the limit.
  Scene s;
  s.box = Box{6, 6, 6, false};
  s.model = paper_model(0.1);
  s.bottom.add(Vec3(3, 3, -0.5));
  s.top.add(Vec3(3, 3, 6.5));
  s.grains.add(Vec3(1, 1, 3));
  Engine e(s);
  e.set_applied_stress({1e-1, 0});
  try {
    e.run(100000);
    FAIL();
  } catch (const EngineError& err) {
    EXPECT_EQ(err.kind, EngineError::Kind::plate_runaway);
    EXPECT_GT(err.time, 0.0);
    EXPECT_NE(std::string(err.what()).find("runs away"), std::string::npos);
  }
}

}  // namespace
}  // namespace jamfarm
