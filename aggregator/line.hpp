#pragma once
// The three lines of the phase diagram by name, what each is read from, and
// how a line was fitted: the one place that knows "phi_J1" is the divergence
// of t_jam, for the fits, the tables, the plots and the adaptive rounds.
#include <array>
#include <string>

namespace jamfarm {

enum class Line { J1, J2, J3 };
inline constexpr std::array<Line, 3> kLines{Line::J1, Line::J2, Line::J3};
const char* to_string(Line l);                // "J1", "J2", "J3"
const char* line_name(Line l);                // "phi_J1", ...
Line line_from_string(const std::string& s);  // either spelling; throws std::invalid_argument

struct LineInfo {
  const char* key;       // "J1": in specs
  const char* name;      // "phi_J1": in tables and messages
  const char* law;       // the power law fitted, as the tables state it
  const char* exponent;  // its exponent's name: alpha, gamma, beta
  const char* quantity;  // the measured quantity, in file names: tjam, eta, slip
  const char* label;     // the quantity with its unit, for axes
  const char* legend;    // the line, for the phase diagram's key
  const char* distance;  // phi's distance to the line, for axes
  bool above;            // the data lie above the line in phi (J1), else below
  bool vanishes;         // the quantity vanishes at the line (J3: a positive exponent), else diverges
};
const LineInfo& info(Line l);

enum class FitMethod { power_law, power_law_at_bracket, inflection };
const char* to_string(FitMethod m);  // "power law", "power law, held at the bracket", "inflection"

// A value and its error as every console message writes them: "0.6425 +-
// 0.0006", both to `decimals` (4 for a phi_J, 2 for an exponent), or more
// where the error would otherwise print as 0.
std::string estimate_text(double value, double error, int decimals = 4);
// An asymmetric one, "0.5800 -0.0100 +0.0025" (the +- form when both agree).
std::string estimate_text(double value, double below, double above, int decimals);
std::string fixed_text(double value, int decimals);  // printf's %.*f

}  // namespace jamfarm
