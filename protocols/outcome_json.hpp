#pragma once
// RunOutcome as JSON: what `jamfarm run-one --json` prints and the catalog
// stores (docs/catalog.md). Absent values (no steady flow, censored t_jam, ...)
// are null, never a made-up number.
#include <nlohmann/json.hpp>
#include <ostream>

#include "protocols/run_outcome.hpp"

namespace jamfarm {

nlohmann::json outcome_to_json(const RunOutcome& o, bool with_series = false);
// A series as the catalog stores it: {"columns": [names], "rows": [[values]]}
// (time_series.hpp: kSampleColumns).
nlohmann::json series_to_json(const std::vector<Sample>& samples);
// A series as CSV, a header of the column names first.
void write_series_csv(const std::vector<Sample>& samples, std::ostream& out);
void write_series_csv(const RunOutcome& o, std::ostream& out);

}  // namespace jamfarm
