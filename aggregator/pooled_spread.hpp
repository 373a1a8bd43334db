#pragma once
// The error of a point's mean over its seeds, for the fits, from the spread
// between seeds pooled over the point and its neighbours in phi.
//
// Near a line the seeds of one point differ far more than a run's own
// noise (paper box, eta at phi 0.6375: 21% between 17 seeds, ~1% within a
// run), and that spread changes slowly with phi. A point's own two or three
// runs estimate it badly: two seeds that happen to agree give a standard
// error of 3% where 15% is the truth, and the fit then leans on that point
// (chi2/dof 17 for the paper box's eta). So the relative variance between
// seeds is pooled, weighted by its degrees of freedom, over the point and
// up to `neighbours` points on each side, and the point's error is
// value * s_pooled / sqrt(n). A point with one run gets its neighbours'
// spread instead of a placeholder. With no point of two runs in the window
// the point keeps its own error.
#include <vector>

#include "aggregator/points.hpp"
#include "aggregator/power_law_fit.hpp"

namespace jamfarm {

// means: in order of phi; returns one error per mean.
std::vector<double> pooled_errors(const std::vector<Estimate>& means, int neighbours = 2);

// The points' means (in order of phi) as a fit sees them: each with its
// pooled error, at least 0.1% of the value.
FitData fit_data(const std::vector<double>& phi, const std::vector<Estimate>& means);

}  // namespace jamfarm
