// Collisions and conservation laws through the whole engine.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/engine.hpp"
#include "test_scenes.hpp"

namespace jamfarm {
namespace {

using testing::periodic_box;
using testing::random_gas;

struct Collision {
  double restitution, contact_time;
};

// Two grains meet head on along x, touching exactly at t = 0 with closing
// speed v0. The contact time is counted in whole steps: it is resolved to one
// dt (2% of t_c at dt = 1e-4) and its start is exact.
Collision head_on(Engine& e, std::size_t a, std::size_t b, double v0, bool against_plate) {
  int contact_steps = 0;
  for (int s = 0; s < 2000; ++s) {
    e.step();
    if (e.observables().contacts > 0) ++contact_steps;
    else if (contact_steps > 0) break;
  }
  const double v_after = against_plate ? e.velocity(a).z() : e.velocity(a).x() - e.velocity(b).x();
  return {std::abs(v_after) / v0, contact_steps * e.model().dt};
}

TEST(HeadOn, GrainGrainMatchesAnalyticSpringDashpot) {
  Scene s = periodic_box(6.0, paper_model(0.1));
  s.grains.add(Vec3(2.0, 3.0, 3.0));
  s.grains.add(Vec3(3.0, 3.0, 3.0));
  const double v0 = 1.0;
  s.grains.v[0] = Vec3(0.5 * v0, 0, 0);
  s.grains.v[1] = Vec3(-0.5 * v0, 0, 0);
  Engine e(s);
  const Collision c = head_on(e, 0, 1, v0, false);
  const double e_th = restitution_coefficient(s.model, 0.5), tc_th = collision_time(s.model, 0.5);
  EXPECT_NEAR(e_th, 0.883, 1e-3);
  EXPECT_NEAR(tc_th, 4.97e-3, 1e-5);
  // Velocity Verlet on the damped oscillator errs by O((omega dt)^2) ~ 4e-3 of
  // the phase, which moves e by well under 0.5%.
  EXPECT_NEAR(c.restitution, e_th, 5e-3 * e_th);
  EXPECT_NEAR(c.contact_time, tc_th, 1.01 * s.model.dt);
}

TEST(HeadOn, GrainAgainstFixedPlateUsesTheGrainMass) {
  // One grain straight down onto a bottom-plate grain: m_eff = M.
  Scene s;
  s.box = Box{8, 8, 6, false};
  s.model = paper_model(0.1);
  s.bottom.add(Vec3(4, 4, -0.5));
  s.top.add(Vec3(4, 4, 6.5));
  s.grains.add(Vec3(4, 4, 0.5));
  const double v0 = 1.0;
  s.grains.v[0] = Vec3(0, 0, -v0);
  Engine e(s);
  const Collision c = head_on(e, 0, 0, v0, true);
  const double e_th = restitution_coefficient(s.model, 1.0), tc_th = collision_time(s.model, 1.0);
  EXPECT_NEAR(c.restitution, e_th, 5e-3 * e_th);
  EXPECT_NEAR(c.contact_time, tc_th, 1.01 * s.model.dt);
  EXPECT_GT(c.contact_time, 1.3 * collision_time(s.model, 0.5));  // not the grain-grain m_eff
}

TEST(HeadOn, AcrossThePeriodicBoundaryEqualsInTheInterior) {
  auto run = [](double x0) {
    Scene s = periodic_box(6.0, paper_model(0.3));
    s.grains.add(Vec3(x0, 3.0, 3.0));
    s.grains.add(s.box.wrap(Vec3(x0 + 0.999, 3.1, 3.0)));
    s.grains.v[0] = Vec3(1.0, 0.2, 0);
    Engine e(s);
    e.run(300);
    return std::make_pair(e.velocity(0), e.angular_velocity(0));
  };
  const auto inside = run(2.0), across = run(5.5);
  EXPECT_NEAR((inside.first - across.first).norm(), 0.0, 1e-12);
  EXPECT_NEAR((inside.second - across.second).norm(), 0.0, 1e-10);
}

double total_energy(const Engine& e) {
  const Observables o = e.observables();
  return o.kinetic_translational + o.kinetic_rotational + o.elastic_normal;
}

TEST(Conservation, EnergyWithoutDampingOrFriction) {
  ModelParams m = paper_model(0.0);
  m.gamma_n = 0;
  Engine e(random_gas(80, 6.0, 20.0, m, 7));
  const double e0 = total_energy(e);
  double worst = 0;
  std::size_t collisions = 0;
  for (int s = 0; s < 200; ++s) {
    e.run(100);
    worst = std::max(worst, std::abs(total_energy(e) - e0) / e0);
    collisions += e.observables().contacts;
  }
  EXPECT_GT(collisions, 200u);  // many collisions were sampled
  // Velocity Verlet keeps a linear spring's energy within ~(omega dt)^2 / 8 of
  // the energy in the springs, a few 1e-4 of the total here.
  EXPECT_LT(worst, 1e-3);
}

TEST(Conservation, MomentumInAPeriodicBoxWithFriction) {
  Engine e(random_gas(80, 6.0, 5.0, paper_model(0.5), 11));
  auto momentum = [&] {
    Vec3 p = Vec3::Zero();
    for (std::size_t i = 0; i < e.grain_count(); ++i) p += e.velocity(i);
    return p;
  };
  const Vec3 p0 = momentum();
  std::size_t contacts = 0;
  for (int s = 0; s < 50; ++s) {
    e.run(100);
    contacts += e.observables().contacts;
  }
  EXPECT_GT(contacts, 50u);
  EXPECT_LT((momentum() - p0).norm(), 1e-9 * 80 * 5.0);
}

}  // namespace
}  // namespace jamfarm
