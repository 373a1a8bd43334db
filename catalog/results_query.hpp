#pragma once
// `jamfarm query`: rows of the documented results view (docs/catalog.md),
// filtered by one SQL condition on its columns. The only SQL a user writes
// reaches the catalog here, and only as a condition on that view.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "catalog/catalog.hpp"

namespace jamfarm {

struct ResultsQuery {
  std::string where;                 // e.g. "phi > 0.62 AND regime = 'flow'"; empty: every row
  std::vector<std::string> columns;  // empty: the default columns below
  double time_limit = 60;            // seconds; a query still running then is stopped
};

struct ResultsTable {
  std::vector<std::string> columns;
  std::vector<std::vector<nlohmann::json>> rows;  // null, integer, real or string per cell
};

// The columns shown when none are asked for.
const std::vector<std::string>& default_result_columns();
// The unit of a results column in the simulation's units (D, tau, kn/D:
// docs/catalog.md); "" for counts, flags, names and pure numbers.
std::string result_unit(const std::string& column);
// The columns of the results view of this catalog.
std::vector<std::string> result_columns(Catalog& catalog);
// Rows ordered by sigma, mu, phi, protocol, seed. A column that is not a
// name, a condition with ';', a subquery or a compound select, and an
// unknown column (the valid ones listed), and a query that outruns its time
// limit are std::invalid_argument.
ResultsTable query_results(Catalog& catalog, const ResultsQuery& query);

}  // namespace jamfarm
