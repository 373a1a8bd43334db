#include "catalog/results_query.hpp"

#include "catalog/catalog_sql.hpp"

#include <cctype>
#include <chrono>
#include <map>
#include <optional>
#include <stdexcept>

namespace jamfarm {

const std::vector<std::string>& default_result_columns() {
  static const std::vector<std::string> columns{
      "task", "protocol", "phi",   "sigma", "mu",           "seed", "regime", "v_s", "v_s_err", "eta",
      "t_jam", "censored", "displacement", "slip", "G", "Z",    "P",      "ordered", "stop_reason"};
  return columns;
}

std::string result_unit(const std::string& column) {
  static const std::map<std::string, std::string> units{
      {"sigma", "kn/D"},        {"v_s", "D/tau"},         {"v_s_err", "D/tau"},  {"eta", "kn tau/D"},
      {"eta_err", "kn tau/D"},  {"t_jam", "tau"},         {"t_end", "tau"},      {"displacement", "D"},
      {"runaway_time", "tau"},  {"slip", "D"},            {"G", "kn/D"},         {"G_err", "kn/D"},
      {"P", "kn/D"},            {"U_n", "M D^2/tau^2"},   {"U_t", "M D^2/tau^2"}, {"K_t", "M D^2/tau^2"},
      {"K_r", "M D^2/tau^2"},   {"sim_time", "tau"},      {"wall_seconds", "s"}, {"ordered_at", "tau"}};
  const auto it = units.find(column);
  return it == units.end() ? "" : it->second;
}

std::vector<std::string> result_columns(Catalog& catalog) {
  std::lock_guard lock(CatalogSql::mutex(catalog));
  std::vector<std::string> names;
  sql::Statement info(CatalogSql::db(catalog), "SELECT name FROM pragma_table_info('results')");
  while (info.step()) names.push_back(info.text(0));
  return names;
}

namespace {

// A condition on the results view's rows, not a way into the rest of the
// file: one expression, no subqueries, no compound SELECTs.
void check_condition(const std::string& where) {
  if (where.find(';') != std::string::npos)
    throw std::invalid_argument("--where: one SQL condition on the results, without ';'");
  std::string words = " " + where + " ";
  for (char& c : words)
    c = static_cast<char>(std::isalnum(static_cast<unsigned char>(c)) || c == '_' ? std::tolower(c) : ' ');
  for (const char* word : {" select ", " union ", " with ", " pragma ", " attach "})
    if (words.find(word) != std::string::npos)
      throw std::invalid_argument(std::string("--where: a condition on the results columns only (no") + word +
                                  "clause); for anything else, open the catalog with sqlite3 (docs/catalog.md)");
}

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

}  // namespace

// The time a query may take: a condition such as a recursive CTE could
// otherwise run forever. SQLite calls this every 1000 virtual-machine steps.
class QueryDeadline {
 public:
  QueryDeadline(sql::Db& db, double seconds) : db_(db), end_(clock::now() + std::chrono::duration_cast<clock::duration>(std::chrono::duration<double>(seconds))) {
    sqlite3_progress_handler(db_.handle(), 1000, &QueryDeadline::check, this);
  }
  ~QueryDeadline() { sqlite3_progress_handler(db_.handle(), 0, nullptr, nullptr); }
  bool passed() const { return passed_; }

 private:
  using clock = std::chrono::steady_clock;
  static int check(void* self) {
    auto* d = static_cast<QueryDeadline*>(self);
    d->passed_ = clock::now() > d->end_;
    return d->passed_ ? 1 : 0;
  }
  sql::Db& db_;
  clock::time_point end_;
  bool passed_ = false;
};

ResultsTable query_results(Catalog& catalog, const ResultsQuery& query) {
  const auto& columns = query.columns.empty() ? default_result_columns() : query.columns;
  for (const auto& c : columns) {
    bool name = !c.empty();
    for (char ch : c) name = name && (std::isalnum(static_cast<unsigned char>(ch)) || ch == '_');
    if (!name) throw std::invalid_argument("--columns: \"" + c + "\" is not a column name (see docs/catalog.md)");
  }
  check_condition(query.where);
  const std::string text = "SELECT " + join(columns) + " FROM results" +
                           (query.where.empty() ? "" : " WHERE " + query.where) +
                           " ORDER BY sigma, mu, phi, protocol, seed";
  const std::vector<std::string> valid = result_columns(catalog);
  std::lock_guard lock(CatalogSql::mutex(catalog));
  std::optional<sql::Statement> prepared;
  try {
    prepared.emplace(CatalogSql::db(catalog), text);
  } catch (const sql::SqliteError& e) {
    throw std::invalid_argument(std::string("query: ") + e.what() + " (the results columns: " + join(valid) + ")");
  }
  sql::Statement& q = *prepared;
  ResultsTable table;
  for (int i = 0; i < q.columns(); ++i) table.columns.push_back(q.column_name(i));
  const QueryDeadline deadline(CatalogSql::db(catalog), query.time_limit);
  while (true) {
    try {
      if (!q.step()) break;
    } catch (const sql::SqliteError&) {
      if (!deadline.passed()) throw;
      throw std::invalid_argument("query: stopped after " + std::to_string(static_cast<int>(query.time_limit)) +
                                  " s (--where is a condition on each row; for longer work, sqlite3 on a copy)");
    }
    std::vector<nlohmann::json> row;
    for (int i = 0; i < q.columns(); ++i) switch (q.column_type(i)) {
        case SQLITE_NULL: row.emplace_back(nullptr); break;
        case SQLITE_INTEGER: row.emplace_back(q.integer(i)); break;
        case SQLITE_FLOAT: row.emplace_back(q.real(i)); break;
        default: row.emplace_back(q.text(i));
      }
    table.rows.push_back(std::move(row));
  }
  return table;
}

}  // namespace jamfarm
