#include "protocols/run_outcome.hpp"

#include <stdexcept>

namespace jamfarm {

const char* to_string(Regime r) {
  switch (r) {
    case Regime::flow: return "flow";
    case Regime::flow_then_jam: return "flow_then_jam";
    case Regime::slip_then_jam: return "slip_then_jam";
    case Regime::jam: return "jam";
    case Regime::runaway: return "runaway";
    case Regime::none: return "none";
  }
  return "?";
}

Regime regime_from_string(const std::string& s) {
  for (Regime r : {Regime::flow, Regime::flow_then_jam, Regime::slip_then_jam, Regime::jam, Regime::runaway,
                   Regime::none})
    if (s == to_string(r)) return r;
  throw std::invalid_argument("unknown regime \"" + s + "\"");
}

}  // namespace jamfarm
