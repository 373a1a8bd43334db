// The contact law alone, on two grains with nothing else alive.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "engine/contact_law.hpp"

namespace jamfarm {
namespace {

ModelParams params(double mu) {
  ModelParams p = paper_model(mu);
  return p;
}

TEST(ModelMaps, PaperRestitutionAndCollisionTime) {
  const ModelParams p = paper_model(0.1);
  // shared/physics.md: e ~ 0.88 and t_c ~ 4.97e-3 tau between two grains.
  EXPECT_NEAR(collision_time(p, 0.5), 4.971e-3, 1e-6);
  EXPECT_NEAR(restitution_coefficient(p, 0.5), 0.8832, 1e-4);
  // The inverse map gives back gamma_n.
  EXPECT_NEAR(gamma_n_for_restitution(p.kn, 0.5, restitution_coefficient(p, 0.5)), p.gamma_n, 1e-9);
}

// Grain i pressed onto grain j with a fixed overlap and driven tangentially at
// slip speed w along x (j held still): the elastic spring, then the cap.
struct Pressed {
  ModelParams p = params(0.5);
  double overlap = 1e-3;
  PairKinematics k() const {
    return {Vec3(0, 0, 1.0 - overlap), Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), 0.5, 0.5, 0.5};
  }
};

TEST(ContactLaw, StickBelowCoulombThenSpringBack) {
  Pressed s;
  Vec3 u = Vec3::Zero();
  PairKinematics k = s.k();
  const double fn = s.p.kn * s.overlap;
  // Push to a tangential displacement whose spring force is half the cap.
  const double target = 0.5 * s.p.mu * fn / s.p.kt;
  const int steps = 100;
  k.v_ij = Vec3(target / (steps * s.p.dt), 0, 0);
  ContactForce c;
  for (int n = 0; n < steps; ++n) c = contact_force<true>(k, s.p, u);
  EXPECT_FALSE(c.sliding);
  EXPECT_NEAR(u.x(), target, 1e-12);
  EXPECT_NEAR(c.f[0], -s.p.kt * target, 1e-9);  // F_t = -kt u_t, below mu F_n
  EXPECT_NEAR(c.f[2], fn, 1e-9);
  // Undo the push: the spring returns to zero, no displacement was lost.
  k.v_ij = -k.v_ij;
  for (int n = 0; n < steps; ++n) c = contact_force<true>(k, s.p, u);
  EXPECT_NEAR(u.x(), 0.0, 1e-12);
  EXPECT_NEAR(c.f[0], 0.0, 1e-9);
}

TEST(ContactLaw, SlidesAtCoulombCap) {
  Pressed s;
  Vec3 u = Vec3::Zero();
  PairKinematics k = s.k();
  const double fn = s.p.kn * s.overlap;
  k.v_ij = Vec3(0.01 / (100 * s.p.dt), 0, 0);  // far beyond the cap's displacement
  ContactForce c;
  for (int n = 0; n < 100; ++n) c = contact_force<true>(k, s.p, u);
  EXPECT_TRUE(c.sliding);
  const double ft = std::hypot(c.f[0], c.f[1]);
  EXPECT_NEAR(ft, s.p.mu * fn, 1e-9 * fn);             // |F_t| = mu |F_n|
  EXPECT_NEAR(u.x(), s.p.mu * fn / s.p.kt, 1e-12);     // the stored spring was rescaled
  // Reversing unloads elastically at once: the next step is no longer at the cap.
  k.v_ij = -k.v_ij * 1e-3;
  c = contact_force<true>(k, s.p, u);
  EXPECT_FALSE(c.sliding);
  EXPECT_LT(std::abs(c.f[0]), s.p.mu * fn);
}

TEST(ContactLaw, SeparationErasesHistory) {
  Pressed s;
  Vec3 u(1e-4, 0, 0);
  PairKinematics k = s.k();
  k.r_ij = Vec3(0, 0, 1.01);
  const ContactForce c = contact_force<true>(k, s.p, u);
  EXPECT_FALSE(c.in_contact);
  EXPECT_EQ(u, Vec3::Zero());
}

TEST(ContactLaw, TangentialSpringFollowsTheRollingContact) {
  // A stored spring with a normal component (the contact rolled) is brought
  // back into the tangent plane.
  Pressed s;
  Vec3 u(1e-5, 0, 2e-6);
  PairKinematics k = s.k();
  contact_force<true>(k, s.p, u);
  EXPECT_NEAR(u.z(), 0.0, 1e-20);
  EXPECT_NEAR(u.x(), 1e-5, 1e-20);
}

TEST(ContactLaw, FrictionlessPathEqualsFullPathAtMuZero) {
  ModelParams p = params(0.0);
  PairKinematics k{Vec3(0.3, -0.2, 0.9), Vec3(1.0, 2.0, -3.0), Vec3(4, 5, 6), Vec3(-1, 0, 2), 0.5, 0.5, 0.5};
  Vec3 u1 = Vec3::Zero(), u2 = Vec3::Zero();
  const ContactForce a = contact_force<true>(k, p, u1);
  const ContactForce b = contact_force<false>(k, p, u2);
  for (int c = 0; c < 3; ++c) {
    EXPECT_EQ(a.f[c], b.f[c]);
    EXPECT_EQ(a.n_cross_ft[c], 0.0);
  }
}

TEST(ContactLaw, NewtonThirdLawAndTorques) {
  ModelParams p = params(0.3);
  PairKinematics k{Vec3(0.1, 0.2, 0.97), Vec3(0.5, -1.0, -2.0), Vec3(1, 2, 3), Vec3(-3, 1, 0), 0.5, 0.5, 0.5};
  Vec3 u = Vec3::Zero();
  const ContactForce c = contact_force<true>(k, p, u);
  ASSERT_TRUE(c.in_contact);
  // The torque is perpendicular to n and to the tangential force.
  const Vec3 n = k.r_ij.normalized();
  const Vec3 t = c.torque_on(0.5);
  EXPECT_NEAR(t.dot(n), 0.0, 1e-9);
  const Vec3 ft = c.force_on_i() - c.force_on_i().dot(n) * n;
  EXPECT_NEAR(t.dot(ft), 0.0, 1e-6);
  EXPECT_NEAR(t.norm(), 0.5 * ft.norm(), 1e-9);
}

// ---------------------------------------------------------------------------
// Oblique impact of a sphere (R = D/2, M, I = M D^2/10) on an immovable flat
// wall: the wall is a fixed grain of radius 1e4 D, so n stays fixed and the
// rigid-body results apply. Integrated with the engine's velocity Verlet.
struct Impact {
  Vec3 v, w;  // after the impact
};

Impact impact_on_wall(const ModelParams& p, double vn, double vt, double spin) {
  const double R = 0.5, big = 1e4, m = 1.0, I = 0.1 * m;
  Vec3 x(0, 0, big + R), v(vt, 0, -vn), w(0, spin, 0), f = Vec3::Zero(), tq = Vec3::Zero(), u = Vec3::Zero();
  bool touched = false;
  for (int step = 0; step < 100000; ++step) {
    v += 0.5 * p.dt * f / m;
    w += 0.5 * p.dt * tq / I;
    x += p.dt * v;
    const ContactForce c = contact_force<true>({x, v, w, Vec3::Zero(), R, big, m}, p, u);
    f = c.force_on_i();
    tq = c.torque_on(R);
    v += 0.5 * p.dt * f / m;
    w += 0.5 * p.dt * tq / I;
    touched |= c.in_contact;
    if (touched && !c.in_contact) break;
  }
  return {v, w};
}

TEST(ObliqueImpact, GrossSlidingMatchesRigidBody) {
  // Sliding all through the contact (slip 5 >> mu (1+e) v_n 7/2): the tangential
  // impulse is mu times the normal one. With gamma_n = 0, e = 1 and F_n >= 0
  // throughout, so the rigid-body result is exact up to the integrator:
  //   dv_t = -2 mu v_n,  d omega = (5/2) dv_t / R  (I = 2/5 M R^2).
  ModelParams p = params(0.2);
  p.gamma_n = 0;
  const double vn = 1.0, vt = 5.0;
  const Impact r = impact_on_wall(p, vn, vt, 0.0);
  EXPECT_NEAR(r.v.z(), vn, 1e-3 * vn);
  EXPECT_NEAR(r.v.x(), vt - 2 * p.mu * vn, 2e-3 * p.mu * vn);
  // The friction force -mu F_n x_hat acts at the contact point -R z_hat: its
  // torque -R z_hat x (-F x_hat) = +R F y_hat spins the grain up about +y.
  const double dw = 2.5 * 2 * p.mu * vn / 0.5;
  EXPECT_NEAR(r.w.y(), dw, 2e-3 * dw);
}

TEST(ObliqueImpact, GrossSlidingWithDampingUsesTheNormalImpulse) {
  // With the paper's gamma_n the normal impulse is M (1 + e) v_n, e from the
  // analytic map at m_eff = M; the tangential impulse is mu times it, up to the
  // short tail where the dashpot makes F_n < 0 (|F_n| is capped, not F_n):
  // that tail is ~1% of the impulse, hence the tolerance.
  const ModelParams p = params(0.2);
  const double vn = 1.0, vt = 5.0, e = restitution_coefficient(p, 1.0);
  const Impact r = impact_on_wall(p, vn, vt, 0.0);
  EXPECT_NEAR(r.v.z(), e * vn, 2e-3);
  EXPECT_NEAR(vt - r.v.x(), p.mu * (1 + e) * vn, 0.02 * p.mu * (1 + e) * vn);
}

TEST(ObliqueImpact, StickingLimitReversesTheSlip) {
  // Never at the cap (mu huge): the contact point's tangential motion is a
  // harmonic oscillator of mass m_t = M / (1 + M R^2 / I) = 2/7 M on the spring
  // kt = 2/7 kn, so omega_t = sqrt(kn / M) = the normal frequency. With
  // gamma_n = 0 the contact lasts half a period of both: the slip velocity
  // comes out reversed, v_s' = -v_s, i.e. dv_t = -(2/7) 2 v_s.
  ModelParams p = params(1e6);
  p.gamma_n = 0;
  const double vn = 1.0, vt = 0.3;
  const Impact r = impact_on_wall(p, vn, vt, 0.0);
  // Contact point velocity: v + w x (-R z_hat); its x component is v_x - R w_y.
  const double vs_before = vt, vs_after = r.v.x() - 0.5 * r.w.y();
  EXPECT_NEAR(vs_after, -vs_before, 0.01 * vt);
  EXPECT_NEAR(r.v.x(), vt - 2.0 / 7.0 * 2 * vs_before, 0.01 * vt);
}

}  // namespace
}  // namespace jamfarm
