#include "aggregator/line.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace jamfarm {

const LineInfo& info(Line l) {
  static const LineInfo lines[] = {
      {"J1", "phi_J1", "t_jam = A (phi - phi_J1)^-alpha", "alpha", "tjam", "mean t_jam (tau)", "phi_J1 (t_jam diverges)",
       "phi - phi_J1", true, false},
      {"J2", "phi_J2", "eta = B (phi_J2 - phi)^-gamma", "gamma", "eta", "eta (k_n tau / D)", "phi_J2 (eta diverges)", "phi_J2 - phi",
       false, false},
      {"J3", "phi_J3", "Delta L = C (phi_J3 - phi)^beta, or the inflection of Delta L(phi)", "beta", "slip", "Delta L (D)",
       "phi_J3 (Delta L vanishes)", "phi_J3 - phi", false, true},
  };
  return lines[static_cast<int>(l)];
}

const char* to_string(Line l) { return info(l).key; }

const char* line_name(Line l) { return info(l).name; }

Line line_from_string(const std::string& s) {
  for (Line l : kLines)
    if (s == to_string(l) || s == line_name(l)) return l;
  throw std::invalid_argument("\"" + s + "\" is not a line (expected J1, J2 or J3)");
}

const char* to_string(FitMethod m) {
  switch (m) {
    case FitMethod::power_law: return "power law";
    case FitMethod::power_law_at_bracket: return "power law, held at the bracket";
    case FitMethod::inflection: return "inflection";
  }
  return "?";
}

std::string fixed_text(double value, int decimals) {
  char b[48];
  std::snprintf(b, sizeof b, "%.*f", decimals, value);
  return b;
}

namespace {
// At least `decimals`, more (up to 8) until the error shows a nonzero digit.
int decimals_for(double error, int decimals) {
  while (decimals < 8 && std::abs(error) * std::pow(10.0, decimals) < 1.0 && error != 0) ++decimals;
  return decimals;
}
}  // namespace

std::string estimate_text(double value, double error, int decimals) {
  decimals = decimals_for(error, decimals);
  return fixed_text(value, decimals) + " +- " + fixed_text(error, decimals);
}

std::string estimate_text(double value, double below, double above, int decimals) {
  decimals = decimals_for(std::min(below, above), decimals);
  if (fixed_text(below, decimals) == fixed_text(above, decimals)) return estimate_text(value, below, decimals);
  return fixed_text(value, decimals) + " -" + fixed_text(below, decimals) + " +" + fixed_text(above, decimals);
}

}  // namespace jamfarm
