#pragma once
// The Silbert et al. (PRE 64, 051302, 2001) spring-dashpot contact with
// tangential history, as a pure function of one pair's kinematics: testable on
// two grains with nothing else alive; the engine's pair loop calls it inline.
#include <cmath>

#include "engine/model.hpp"
#include "engine/vec.hpp"

namespace jamfarm {

struct PairKinematics {
  Vec3 r_ij;             // r_i - r_j (nearest image), from j to i
  Vec3 v_ij;             // v_i - v_j
  Vec3 omega_i, omega_j;  // angular velocities
  double radius_i, radius_j;
  double m_eff;          // M_i M_j / (M_i + M_j); M_i when j is immovable
};

struct ContactForce {
  // Plain components, not Eigen vectors: this is returned from the innermost
  // loop, and mixing scalar writes with packed reads stalls store forwarding.
  double f[3] = {0, 0, 0};           // force on i; j receives the opposite (Newton's third law)
  double n_cross_ft[3] = {0, 0, 0};  // n x F_t: the torque on i is -R_i n x F_t, on j -R_j n x F_t
  double overlap = 0;     // delta = R_i + R_j - |r_ij| (> 0 in contact)
  double normal_force = 0;  // signed magnitude of F_n along n (> 0 repulsive)
  bool in_contact = false;
  bool sliding = false;   // the Coulomb cap was enforced this step

  Vec3 force_on_i() const { return {f[0], f[1], f[2]}; }
  Vec3 torque_on(double radius) const { return -radius * Vec3(n_cross_ft[0], n_cross_ft[1], n_cross_ft[2]); }
};

// One evaluation of the contact law, advancing the stored elastic tangential
// displacement `u_t` (the pair's history) by one step of length dt.
//   normal:      F_n = kn delta n - gamma_n m_eff (v_ij . n) n
//   tangential:  u_t += v_slip dt, with v_slip the relative velocity of the two
//                surfaces at the contact point; u_t is projected back into the
//                current tangent plane as the contact rolls (as LAMMPS does: the
//                length this loses per step is O((omega dt)^2), ~1e-5, and a
//                sliding contact's spring is reset by the cap anyway); trial F_t = -kt u_t - gamma_t m_eff v_slip; if
//                |F_t| > mu |F_n| the force is capped to mu |F_n| and u_t is
//                rescaled to the spring that gives the capped force (sliding).
//   torques:     tau_i = -R_i n x F_t, tau_j = -R_j n x F_t (the lever arm of
//                the slip velocity, so the contact does no spurious work; it equals
//                -(1/2) r_ij x F_t up to O(delta/D)).
//   separation:  u_t is erased.
// With Friction = false (mu = 0) no tangential term, torque or history is touched.
template <bool Friction>
[[gnu::always_inline]] inline ContactForce contact_force(const PairKinematics& k, const ModelParams& p, Vec3& u_t) {
  // Written out in components: this is the engine's innermost loop, and Eigen's
  // packet code for unaligned 3-vectors costs about twice the instructions.
  ContactForce out;
  const double dx = k.r_ij.x(), dy = k.r_ij.y(), dz = k.r_ij.z();
  const double r2 = dx * dx + dy * dy + dz * dz;
  const double rsum = k.radius_i + k.radius_j;
  if (r2 >= rsum * rsum) {
    if constexpr (Friction) u_t.setZero();
    return out;
  }
  const double r = std::sqrt(r2), inv_r = 1.0 / r;
  const double nx = dx * inv_r, ny = dy * inv_r, nz = dz * inv_r;
  const double vx = k.v_ij.x(), vy = k.v_ij.y(), vz = k.v_ij.z();
  const double vn = vx * nx + vy * ny + vz * nz;
  const double fn = p.kn * (rsum - r) - p.gamma_n * k.m_eff * vn;
  out.in_contact = true;
  out.overlap = rsum - r;
  out.normal_force = fn;
  double fx = fn * nx, fy = fn * ny, fz = fn * nz;
  if constexpr (Friction) {
    // Slip velocity of the surfaces at the contact point:
    // v_ij - (v_ij.n) n - (R_i omega_i + R_j omega_j) x n.
    const double wx = k.radius_i * k.omega_i.x() + k.radius_j * k.omega_j.x();
    const double wy = k.radius_i * k.omega_i.y() + k.radius_j * k.omega_j.y();
    const double wz = k.radius_i * k.omega_i.z() + k.radius_j * k.omega_j.z();
    const double sx = vx - vn * nx - (wy * nz - wz * ny);
    const double sy = vy - vn * ny - (wz * nx - wx * nz);
    const double sz = vz - vn * nz - (wx * ny - wy * nx);
    // Increment the spring by the slip, then bring it back into the current
    // tangent plane.
    double ux = u_t.x() + sx * p.dt, uy = u_t.y() + sy * p.dt, uz = u_t.z() + sz * p.dt;
    const double un = ux * nx + uy * ny + uz * nz;
    ux -= un * nx;
    uy -= un * ny;
    uz -= un * nz;
    // Trial force, then the Coulomb cap |F_t| <= mu |F_n|.
    const double gm = p.gamma_t * k.m_eff;
    double tx = -p.kt * ux - gm * sx, ty = -p.kt * uy - gm * sy, tz = -p.kt * uz - gm * sz;
    const double ft2 = tx * tx + ty * ty + tz * tz;
    const double cap = p.mu * std::abs(fn);
    if (ft2 > cap * cap) {
      const double scale = cap / std::sqrt(ft2);
      tx *= scale;
      ty *= scale;
      tz *= scale;
      // The spring that gives the capped force (sliding).
      const double inv_kt = 1.0 / p.kt;
      ux = -(tx + gm * sx) * inv_kt;
      uy = -(ty + gm * sy) * inv_kt;
      uz = -(tz + gm * sz) * inv_kt;
      out.sliding = true;
    }
    u_t.x() = ux;
    u_t.y() = uy;
    u_t.z() = uz;
    fx += tx;
    fy += ty;
    fz += tz;
    out.n_cross_ft[0] = ny * tz - nz * ty;
    out.n_cross_ft[1] = nz * tx - nx * tz;
    out.n_cross_ft[2] = nx * ty - ny * tx;
  }
  out.f[0] = fx;
  out.f[1] = fy;
  out.f[2] = fz;
  return out;
}

}  // namespace jamfarm
