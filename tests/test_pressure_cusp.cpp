// phi_J3 from the cusp of the jammed packings' pressure
// (aggregator/pressure_cusp.hpp), on synthetic runs with a known cusp.
#include <gtest/gtest.h>

#include <cmath>

#include "aggregator/lines.hpp"
#include "engine/random.hpp"
#include "tests/synthetic_flows.hpp"

namespace jamfarm {
namespace {

std::vector<double> phis_from(double from, double to, double step) {
  std::vector<double> out;
  for (double phi = from; phi < to + 1e-9; phi += step) out.push_back(std::round(phi * 1e4) / 1e4);
  return out;
}

// Drawn with a 3% scatter between seeds (the paper box's jammed P: 1 - 4%),
// 4 seeds at 11 phi, the cusp at 0.6653: located every time, within one of
// its errors in about two thirds of the campaigns and within three in all
// but one at most. (With the bootstrap's spread alone, the spread of 4
// seeds, the errors were 1.4 times too small: 2 of 20 beyond three.)
TEST(PressureCusp, AKnownCuspIsLocatedWithinItsError) {
  Random rng(11);
  const double truth = 0.6653;
  const int campaigns = 20;
  int within_one = 0, within_three = 0;
  LineOptions o;
  o.bootstrap = 100;
  for (int c = 0; c < campaigns; ++c) {
    const PhaseLines l = fit_lines(testing::jammed_with_pressure_cusp(phis_from(0.64, 0.68, 0.004), 4, truth, 0.03, rng), o);
    const PressureCusp& cusp = l.j3_cusp;
    ASSERT_TRUE(cusp.ok) << cusp.reason;
    EXPECT_GT(cusp.phi_c_err, 0);
    EXPECT_LT(cusp.phi_c_err, 0.003) << to_text(cusp);
    EXPECT_GT(cusp.slope_above, 0.2) << to_text(cusp);
    EXPECT_EQ(cusp.points, 11);
    EXPECT_EQ(cusp.runs, 44);
    within_one += std::abs(cusp.phi_c - truth) <= cusp.phi_c_err;
    within_three += std::abs(cusp.phi_c - truth) <= 3 * cusp.phi_c_err;
  }
  EXPECT_GE(within_one, 0.45 * campaigns);
  EXPECT_LE(within_one, 0.95 * campaigns);
  EXPECT_GE(within_three, campaigns - 1);
}

// What is not a cusp says why: a pressure that rises as one straight line,
// a break with only two phi above it (the rise drawn through two points:
// not located, and the planner is told where), and runs with no pressure.
TEST(PressureCusp, NoCuspSaysWhy) {
  Random rng(3);
  std::vector<RunRecord> line = testing::jammed_with_pressure_cusp(phis_from(0.60, 0.64, 0.005), 4, 0.55, 0.02, rng);
  const PressureCusp straight = pressure_cusp(summarize_points(line));
  EXPECT_FALSE(straight.ok);
  EXPECT_NE(straight.reason.find("no cusp: a broken line improves on a straight one by F ="), std::string::npos)
      << straight.reason;

  std::vector<double> phis = phis_from(0.64, 0.66, 0.005);
  phis.insert(phis.end(), {0.67, 0.68});
  const PressureCusp few = pressure_cusp(summarize_points(testing::jammed_with_pressure_cusp(phis, 4, 0.664, 0.005, rng)));
  EXPECT_FALSE(few.ok);
  EXPECT_TRUE(few.few_above);
  EXPECT_EQ(few.points_above, 2);
  EXPECT_NEAR(few.phi_c, 0.664, 0.002) << few.reason;
  EXPECT_NE(few.reason.find("with 2 phi above it where creep runs jammed (the rise needs 3)"), std::string::npos) << few.reason;

  // A phi at the break (within the phi grid) is not on the rise.
  phis = phis_from(0.64, 0.66, 0.005);
  phis.insert(phis.end(), {0.664, 0.67, 0.68});
  const PressureCusp at = pressure_cusp(summarize_points(testing::jammed_with_pressure_cusp(phis, 4, 0.664, 0.002, rng)));
  EXPECT_NEAR(at.phi_c, 0.664, 0.001) << at.reason;
  EXPECT_TRUE(at.few_above) << to_text(at);
  EXPECT_EQ(at.points_above, 2) << to_text(at);

  for (RunRecord& r : line) r.P = 0;
  const PressureCusp none = pressure_cusp(summarize_points(line));
  EXPECT_FALSE(none.ok);
  EXPECT_EQ(none.reason, "no pressure recorded for the jammed runs");
  line.resize(8);  // two phi
  EXPECT_NE(pressure_cusp(summarize_points(line)).reason.find("too few phi where creep runs jammed: 2"), std::string::npos);
}

// A break where P only stops falling is not a cusp. The points are the
// stress campaign's at 5e-4 (results/lines-vs-sigma-8x8x8/, 8 x 8 x 8 D:
// each phi's mean P of the jammed runs, its error, the runs): a plateau
// whose tightly measured points scatter, and the rise at 0.6587 - 0.67.
// Unconstrained, the best broken line put the break at 0.619, dP/dphi
// -0.195 below and 0.008 above, and it was reported as the cusp (0.6190
// +- 0.0167); the break is found now where P turns up, 0.6531 - 0.6587.
TEST(PressureCusp, ABreakWherePOnlyStopsFallingIsNotACusp) {
  const double table[][4] = {
      {0.6173, 0.0024806422, 0.0024806422, 1}, {0.618, 0.0024520908, 0.0024520908, 1},
      {0.6187, 0.0021569717, 2.2855192e-05, 2}, {0.6194, 0.0021835745, 0.000120843, 2},
      {0.6201, 0.0020031319, 0.00019544343, 2}, {0.6222, 0.0021796001, 2.5844004e-05, 2},
      {0.625, 0.0022419128, 6.15508e-05, 6},     {0.6292, 0.0022323112, 0.00012640477, 2},
      {0.6308, 0.0023352601, 6.7319169e-05, 4},  {0.6324, 0.0022611324, 4.9626239e-05, 2},
      {0.6356, 0.0022563292, 0.00010750505, 2},  {0.6419, 0.0020382799, 1.5135778e-05, 2},
      {0.6475, 0.0021672336, 0.00026493382, 4},  {0.6531, 0.0020527958, 0.0020527958, 1},
      {0.6559, 0.0019430671, 2.9963032e-05, 2},  {0.6587, 0.0048615917, 0.0016835375, 2},
      {0.67, 0.0072658151, 0.0012139585, 4}};
  std::vector<PointSummary> points;
  for (const auto& row : table) {
    PointSummary p;
    p.phi = row[0];
    p.sigma = 5e-4;
    p.mu = 0.1;
    p.P_jammed = Estimate{row[1], row[2], static_cast<int>(row[3])};
    points.push_back(p);
  }
  const PressureCusp c = pressure_cusp(points);
  EXPECT_TRUE(c.ok || c.few_above) << c.reason;
  EXPECT_GT(c.phi_c, 0.6531) << to_text(c);
  EXPECT_LT(c.phi_c, 0.6587) << to_text(c);
  EXPECT_GT(c.slope_above, 0.2) << to_text(c);  // the packings' compression: 0.25 - 0.37 in every catalog
  EXPECT_LT(std::abs(c.slope_below), 0.05) << to_text(c);

  // And a pressure that only falls, then levels off, has no cusp at all.
  std::vector<PointSummary> falling;
  for (int k = 0; k < 8; ++k) {
    PointSummary p;
    p.phi = 0.62 + 0.005 * k;
    p.P_jammed = Estimate{0.002 + (k < 3 ? 0.0004 * (3 - k) : 0.0), 2e-5, 4};
    falling.push_back(p);
  }
  const PressureCusp none = pressure_cusp(falling);
  EXPECT_FALSE(none.ok);
  EXPECT_FALSE(none.few_above);
  EXPECT_NE(none.reason.find("no cusp"), std::string::npos) << none.reason;
}

}  // namespace
}  // namespace jamfarm
