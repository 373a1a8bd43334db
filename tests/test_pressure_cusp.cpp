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

}  // namespace
}  // namespace jamfarm
