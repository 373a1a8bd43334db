#pragma once
// When is a pair list, built from the positions of some moment with a skin,
// still complete: no pair left out of it can have come into contact? The
// rule the engine applies to its neighbour list (skin) and to the pruned list
// it scans every step (prune skin), each with its own reference moment.
//
// Two bounds, the cheap one first:
//  - displacement: two particles approach by at most twice the largest
//    displacement since the reference, so the list holds while
//    2 max|Delta| + growth <= skin (growth: how much the largest contact
//    distance has grown since, by inflation);
//  - shear (docs/engine.md): a sheared packing moves as a whole along a
//    velocity profile, and only the displacements relative to it can bring an
//    unlisted pair into contact. Displacements Delta_i are split into a linear
//    profile U(z) = b + a z in the xy plane (least squares over every particle,
//    plates included) and residuals r_i (with the z displacement), R =
//    max |r_i|. An unlisted pair had |d0| >= rc0 + skin; to touch now it needs
//    |d| < rc0 + growth, hence |d0_z| < rc0 + growth + 2R, and its approach is
//    |Delta_i - Delta_j| <= |a| |d0_z| + 2R. So no pair is missed while
//    |a| (rc0 + growth + 2R) + 2R + growth <= skin. Needs z not periodic.
#include <cstddef>
#include <vector>

#include "engine/vec.hpp"

namespace jamfarm {

// The shear bound's max over grains i < n of |r_i|^2, r_i the displacement
// x_i - x0_i less the profile b + z0_i a (xy) and with its z: with AVX-512
// where the CPU has it; the reference is the portable loop, and both give
// the same number (a maximum of the same values).
double max_residual2(const Vec3* x, const Vec3* x0, std::size_t n, const Vec2& a, const Vec2& b);
double max_residual2_reference(const Vec3* x, const Vec3* x0, std::size_t n, const Vec2& a, const Vec2& b);

class ListValidity {
 public:
  // The reference moment: particles are grains 0..n-1, then the bottom plate's
  // grains up to first_top, then the top plate's (which move with plate_x;
  // plate grains never move in z).
  void reset(const std::vector<Vec3>& x, std::size_t n, std::size_t first_top, const Vec2& plate_x,
             double contact_range);

  // The grains' positions at the reference moment (the step loop measures the
  // largest displacement from them).
  const std::vector<Vec3>& grains() const { return x0_; }
  // The cheap bound alone: the list holds while this is <= skin.
  double approach_bound(double max_grain_displacement2, const Vec2& plate_x, double contact_range) const;
  // Both bounds: true when the list may have missed a pair.
  bool exceeded(const std::vector<Vec3>& x, double max_grain_displacement2, const Vec2& plate_x,
                double contact_range, double skin, bool periodic_z, bool shear_aware) const;

  // Every member, for exact checkpoints (io: BinaryWriter or BinaryReader).
  template <class IO, class Self>
  static void fields(IO& io, Self& self) {
    io.vec(self.x0_);
    io.pod(self.n_);
    io.pod(self.first_top_);
    io.pod(self.count_);
    io.pod(self.plate_x0_);
    io.pod(self.range0_);
    io.pod(self.sz_);
    io.pod(self.szz_);
    io.pod(self.top_sz_);
    io.pod(self.bottom_zmin_);
    io.pod(self.bottom_zmax_);
    io.pod(self.top_zmin_);
    io.pod(self.top_zmax_);
  }

 private:
  bool shear_bound_exceeded(const std::vector<Vec3>& x, const Vec2& plate_x, double growth, double skin) const;

  std::vector<Vec3> x0_;  // grains
  std::size_t n_ = 0, first_top_ = 0, count_ = 0;  // grains, first top-plate particle, all particles
  Vec2 plate_x0_ = Vec2::Zero();
  double range0_ = 0;  // largest contact distance
  // Sums over every particle's z, and the z extent of each plate.
  double sz_ = 0, szz_ = 0, top_sz_ = 0;
  double bottom_zmin_ = 0, bottom_zmax_ = 0, top_zmin_ = 0, top_zmax_ = 0;
};

}  // namespace jamfarm
