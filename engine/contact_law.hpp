#pragma once
// The Silbert et al. (PRE 64, 051302, 2001) spring-dashpot contact with
// tangential history, written once:
//   touching_contact()  the law for one touching pair, on plain numbers: the
//                       engine calls it element by element over batches of
//                       contacts (engine/contact_batch.hpp), where the
//                       compiler vectorises it;
//   contact_force()     the same law as a pure function of one pair's
//                       kinematics, separation included: testable on two
//                       grains with nothing else alive.
#include <cmath>

#include "engine/model.hpp"
#include "engine/vec.hpp"

namespace jamfarm {

// The law's inputs for one pair, and what it returns besides the spring.
struct ContactInputs {
  double dx, dy, dz;  // r_ij = r_i - r_j
  double vx, vy, vz;  // v_ij = v_i - v_j
  double wx, wy, wz;  // R_i omega_i + R_j omega_j
  double rsum;        // R_i + R_j
  double m_eff;
};
struct ContactOutputs {
  double fx, fy, fz;  // force on i
  double cx, cy, cz;  // n x F_t
  double overlap;     // R_i + R_j - |r_ij|
  double sliding;     // 1 if the Coulomb cap was enforced, else 0
};

// One evaluation of the law for a pair in contact (|r_ij| < R_i + R_j),
// advancing the stored elastic tangential displacement u (the pair's
// history) by one step of length p.dt.
//   normal:      F_n = kn delta n - gamma_n m_eff (v_ij . n) n,  n = r_ij/|r_ij|
//   tangential:  u += v_slip dt, with v_slip = v_ij - (v_ij.n) n - w x n the
//                relative velocity of the two surfaces at the contact point
//                (w = R_i omega_i + R_j omega_j); u is projected back into the
//                current tangent plane as the contact rolls (as LAMMPS does: the
//                length this loses per step is O((omega dt)^2), ~1e-5, and a
//                sliding contact's spring is reset by the cap anyway);
//                trial F_t = -kt u - gamma_t m_eff v_slip; if |F_t| > mu |F_n|
//                the force is capped to mu |F_n| and u is rescaled to the
//                spring that gives the capped force (sliding).
//   torques:     tau_i = -R_i n x F_t, tau_j = -R_j n x F_t (the lever arm of
//                the slip velocity, so the contact does no spurious work; it
//                equals -(1/2) r_ij x F_t up to O(delta/D)); returned as n x F_t.
// Branch-free, so that a loop over it vectorises. With Friction = false
// (mu = 0) the tangential part is not computed and u is not touched.
template <bool Friction>
[[gnu::always_inline]] inline ContactOutputs touching_contact(const ModelParams& p, const ContactInputs& in,
                                                              double& ux, double& uy, double& uz) {
  const auto [dx, dy, dz, vx, vy, vz, wx, wy, wz, rsum, m_eff] = in;
  ContactOutputs out;
  auto& [fx, fy, fz, nx_ftx, nx_fty, nx_ftz, overlap, sliding] = out;
  const double r = std::sqrt(dx * dx + dy * dy + dz * dz), inv_r = 1.0 / r;
  const double nx = dx * inv_r, ny = dy * inv_r, nz = dz * inv_r;
  const double vn = vx * nx + vy * ny + vz * nz;
  const double fn = p.kn * (rsum - r) - p.gamma_n * m_eff * vn;
  overlap = rsum - r;
  fx = fn * nx;
  fy = fn * ny;
  fz = fn * nz;
  if constexpr (Friction) {
    const double sx = vx - vn * nx - (wy * nz - wz * ny);
    const double sy = vy - vn * ny - (wz * nx - wx * nz);
    const double sz = vz - vn * nz - (wx * ny - wy * nx);
    // Increment the spring by the slip, then bring it back into the tangent plane.
    double qx = ux + sx * p.dt, qy = uy + sy * p.dt, qz = uz + sz * p.dt;
    const double qn = qx * nx + qy * ny + qz * nz;
    qx -= qn * nx;
    qy -= qn * ny;
    qz -= qn * nz;
    // Trial force, then the Coulomb cap |F_t| <= mu |F_n|.
    const double gm = p.gamma_t * m_eff;
    double tx = -p.kt * qx - gm * sx, ty = -p.kt * qy - gm * sy, tz = -p.kt * qz - gm * sz;
    const double ft = std::sqrt(tx * tx + ty * ty + tz * tz);
    const double cap = p.mu * std::abs(fn);
    const bool slides = ft > cap;
    const double scale = slides ? cap / ft : 1.0;
    tx *= scale;
    ty *= scale;
    tz *= scale;
    // When sliding, the stored spring is the one that gives the capped force.
    ux = slides ? -(tx + gm * sx) / p.kt : qx;
    uy = slides ? -(ty + gm * sy) / p.kt : qy;
    uz = slides ? -(tz + gm * sz) / p.kt : qz;
    sliding = slides ? 1.0 : 0.0;
    fx += tx;
    fy += ty;
    fz += tz;
    nx_ftx = ny * tz - nz * ty;
    nx_fty = nz * tx - nx * tz;
    nx_ftz = nx * ty - ny * tx;
  } else {
    nx_ftx = nx_fty = nx_ftz = 0;
    sliding = 0;
  }
  return out;
}

struct PairKinematics {
  Vec3 r_ij;             // r_i - r_j (nearest image), from j to i
  Vec3 v_ij;             // v_i - v_j
  Vec3 omega_i, omega_j;  // angular velocities
  double radius_i, radius_j;
  double m_eff;          // M_i M_j / (M_i + M_j); M_i when j is immovable
};

struct ContactForce {
  double f[3] = {0, 0, 0};           // force on i; j receives the opposite (Newton's third law)
  double n_cross_ft[3] = {0, 0, 0};  // n x F_t: the torque on i is -R_i n x F_t, on j -R_j n x F_t
  double overlap = 0;                // delta = R_i + R_j - |r_ij| (> 0 in contact)
  bool in_contact = false;
  bool sliding = false;  // the Coulomb cap was enforced this step

  Vec3 force_on_i() const { return {f[0], f[1], f[2]}; }
  Vec3 torque_on(double radius) const { return -radius * Vec3(n_cross_ft[0], n_cross_ft[1], n_cross_ft[2]); }
};

// The law for one pair, touching or not: on separation u_t is erased.
template <bool Friction>
inline ContactForce contact_force(const PairKinematics& k, const ModelParams& p, Vec3& u_t) {
  ContactForce out;
  const double rsum = k.radius_i + k.radius_j;
  if (k.r_ij.squaredNorm() >= rsum * rsum) {
    if constexpr (Friction) u_t.setZero();
    return out;
  }
  const Vec3 w = k.radius_i * k.omega_i + k.radius_j * k.omega_j;
  const ContactOutputs c = touching_contact<Friction>(
      p, {k.r_ij.x(), k.r_ij.y(), k.r_ij.z(), k.v_ij.x(), k.v_ij.y(), k.v_ij.z(), w.x(), w.y(), w.z(), rsum, k.m_eff},
      u_t.x(), u_t.y(), u_t.z());
  out.f[0] = c.fx;
  out.f[1] = c.fy;
  out.f[2] = c.fz;
  out.n_cross_ft[0] = c.cx;
  out.n_cross_ft[1] = c.cy;
  out.n_cross_ft[2] = c.cz;
  out.overlap = c.overlap;
  out.in_contact = true;
  out.sliding = c.sliding != 0;
  return out;
}

}  // namespace jamfarm
