#pragma once
// Profiles across the gap (z): packing fraction and mean streaming velocity
// in slabs, with the plates' velocities at the ends, so that wall slip (a jump
// between the plate and the packing) and shear banding or layering are
// visible. ProfileAverage averages them over time.
#include <vector>

#include "engine/binary_io.hpp"
#include "engine/engine.hpp"

namespace jamfarm {

struct GapProfile {
  std::vector<double> z;            // slab centres, D (0 = bottom plate's inner face)
  std::vector<double> packing;      // volume fraction of grain centres' slab, counted by centre
  std::vector<double> velocity_x;   // mean v_x of the grains in the slab, D/tau (0 if empty)
  double bottom_velocity_x = 0;     // the fixed plate
  double top_velocity_x = 0;        // the driven plate
  // Relative slip at the walls: the velocity profile of the interior (slabs
  // more than 1 D from either face), fitted by a line and extrapolated to
  // the faces z = 0 and z = lz, against the plates' own velocities:
  //   1 - (u(lz) - u(0)) / (v_top - v_bottom).
  // 0 when the packing shears across the whole plate velocity, 1 when the
  // plate slides over a packing that does not shear.
  double wall_slip() const;
};

GapProfile gap_profile(const Engine& engine, int slabs);

// The profiles of a run averaged in blocks of time, so that the average over
// any window of whole blocks (the steady part of a flow, known only at the
// end) can be taken afterwards.
class ProfileAverage {
 public:
  ProfileAverage(int slabs, double lz, double block) : slabs_(slabs), lz_(lz), block_(block) {}
  // One profile at time t (tau, t >= the previous one).
  void add(double t, const GapProfile& p);
  // The mean over the blocks lying within [t0, t1] (empty if none).
  GapProfile mean(double t0, double t1) const;
  void save(BinaryWriter& w) const;
  void load(BinaryReader& r);

 private:
  void close_block();
  int slabs_;
  double lz_, block_;  // gap and block length, D and tau
  // The open block: sums and count.
  std::vector<double> sum_packing_, sum_velocity_;
  double sum_top_ = 0;
  int count_ = 0;
  std::int64_t block_index_ = 0;
  // Closed blocks, slab-major: block b's slab s at b * slabs + s.
  std::vector<double> packing_, velocity_, top_;
  std::vector<std::int64_t> index_;
};

}  // namespace jamfarm
