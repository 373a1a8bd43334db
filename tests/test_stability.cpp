// Numerical stability under stress: the short cases of bench/stability.cpp
// (whose 1e7-step runs are recorded in bench/README.md). Each case runs with
// bounded overlaps and energies, or ends with the engine's clear error.
#include <gtest/gtest.h>

#include <cmath>

#include "test_scenes.hpp"
#include "engine/engine.hpp"
#include "engine/preparation.hpp"

namespace jamfarm {
namespace {

const Box kBox{6, 6, 4, false};
constexpr double kDV = -4.56;  // the demo box's phi calibration

Engine sheared(double phi, double dt) {
  Scene s = prepare_packing(kBox, grains_for_phi(kBox, phi, kDV), paper_model(0.1), testing::lattice_plates(), 1).scene;
  s.model.dt = dt;
  return Engine(s);
}

// Ramps sigma over 0.5 tau (as the creep protocol does), then holds it;
// checks after every 100 steps that the state is finite and bounded.
void shear(Engine& e, double sigma, std::int64_t steps) {
  const double n = static_cast<double>(e.grain_count());
  for (std::int64_t k = 0; k < steps; k += 100) {
    e.set_applied_stress({sigma * std::min(1.0, e.time() / 0.5), 0});
    e.run(100);
    const Observables o = e.observables();
    ASSERT_TRUE(std::isfinite(o.kinetic_translational + o.kinetic_rotational + o.elastic_normal + o.elastic_tangential));
    ASSERT_LT(o.max_overlap, 0.25);
    ASSERT_LT(o.kinetic_translational / n, 1e4);  // v_rms < ~140 D/tau
  }
}

TEST(Stability, DensestPackingUnderFiveTimesThePapersStress) {
  Engine e = sheared(0.70, 1e-4);
  shear(e, 1e-2, 10000);
}

TEST(Stability, TenTimesTheDefaultTimestep) {
  Engine e = sheared(0.66, 1e-3);
  shear(e, 2e-3, 3000);
}

TEST(Stability, TimestepAtThePairLimitFailsClearly) {
  Engine e = sheared(0.66, 3e-3);  // t_c = 5e-3: under two steps per collision
  try {
    shear(e, 2e-3, 2000);
    FAIL() << "dt = 3e-3 cannot resolve the collisions";
  } catch (const EngineError& err) {
    EXPECT_EQ(err.kind, EngineError::Kind::too_fast) << err.what();
    EXPECT_NE(std::string(err.what()).find("dt no longer resolves"), std::string::npos) << err.what();
  }
}

TEST(Stability, StressFarBeyondYieldIsANamedRunaway) {
  Engine e = sheared(0.66, 1e-4);
  try {
    shear(e, 1e-1, 10000);
    FAIL() << "sigma = 0.1 kn/D tears the plate loose";
  } catch (const EngineError& err) {
    // Which limit trips first depends on the load history: the plate grains
    // dig into the packing (overlap) or the plate tears loose (runaway).
    EXPECT_TRUE(err.kind == EngineError::Kind::plate_runaway || err.kind == EngineError::Kind::overlap) << err.what();
    EXPECT_LT(err.time, 0.5);
  }
}

}  // namespace
}  // namespace jamfarm
