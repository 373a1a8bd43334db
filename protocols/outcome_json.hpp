#pragma once
// RunOutcome as JSON: what `jamfarm run-one --json` prints and the catalog
// stores (docs/catalog.md). Absent values (no steady flow, censored t_jam, ...)
// are null, never a made-up number.
#include <nlohmann/json.hpp>
#include <ostream>

#include "protocols/run_outcome.hpp"

namespace jamfarm {

nlohmann::json outcome_to_json(const RunOutcome& o, bool with_series = false);
// The decimated series as CSV: t,sigma,x,v,K_t,K_r,U_n,U_t,Z,P,sliding.
void write_series_csv(const RunOutcome& o, std::ostream& out);

}  // namespace jamfarm
