#pragma once
// The statistical error of a time average of correlated samples, by block
// averaging (Flyvbjerg & Petersen, J. Chem. Phys. 91, 461 (1989)): the
// samples are averaged in blocks of doubling length; once the blocks are
// longer than the correlation time the error estimate stops growing. We report
// the largest estimate over the levels that keep at least 8 blocks.
#include <vector>

namespace jamfarm {

struct BlockAverage {
  double mean = 0;
  double error = 0;    // standard error of the mean
  int blocks = 0;      // blocks at the level that gave the error
  bool reliable = false;  // at least 16 samples and two levels to compare
};

BlockAverage block_average(const std::vector<double>& samples);

// The mean velocity of a trajectory x(t_k) sampled at a uniform interval dt,
// with its error: the block velocities are displacements over blocks.
BlockAverage mean_velocity(const std::vector<double>& x, double dt);

}  // namespace jamfarm
