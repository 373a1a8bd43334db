// jamfarm query: the results view of a catalog as a table, CSV or JSON.
#include <iomanip>
#include <iostream>
#include <sstream>

#include "app/commands.hpp"
#include "catalog/results_query.hpp"

namespace jamfarm::app {

namespace {

std::string csv_escape(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string o = "\"";
  for (char c : s) o += c == '"' ? std::string("\"\"") : std::string(1, c);
  return o + "\"";
}

std::string cell_text(const nlohmann::json& v) {
  if (v.is_null()) return "";
  if (v.is_string()) return v.get<std::string>();
  if (v.is_number_float()) {
    std::ostringstream os;
    os << std::setprecision(6) << v.get<double>();
    return os.str();
  }
  return v.dump();
}

void print_table(const ResultsTable& t) {
  // A second header row gives the units (docs/catalog.md).
  std::vector<std::string> units;
  for (const auto& c : t.columns) units.push_back(result_unit(c).empty() ? "" : "[" + result_unit(c) + "]");
  std::vector<std::size_t> w(t.columns.size());
  for (std::size_t i = 0; i < w.size(); ++i) w[i] = std::max(t.columns[i].size(), units[i].size());
  for (const auto& r : t.rows)
    for (std::size_t i = 0; i < r.size(); ++i) w[i] = std::max(w[i], cell_text(r[i]).size());
  auto line = [&](const auto& cells, auto text) {
    for (std::size_t i = 0; i < cells.size(); ++i)
      std::cout << std::left << std::setw(static_cast<int>(w[i]) + 2) << text(cells[i]);
    std::cout << "\n";
  };
  const auto same = [](const std::string& s) { return s; };
  line(t.columns, same);
  line(units, same);
  for (const auto& r : t.rows) line(r, cell_text);
  std::cout << t.rows.size() << " rows\n";
}

void query(const std::string& db, const ResultsQuery& q, const std::string& format) {
  Catalog catalog(db, Catalog::Access::read_only);
  const ResultsTable t = query_results(catalog, q);
  if (format == "json") {
    nlohmann::json rows = nlohmann::json::array();
    for (const auto& r : t.rows) {
      nlohmann::json o = nlohmann::json::object();
      for (std::size_t i = 0; i < r.size(); ++i) o[t.columns[i]] = r[i];
      rows.push_back(o);
    }
    std::cout << rows.dump(1) << "\n";
  } else if (format == "csv") {
    for (std::size_t i = 0; i < t.columns.size(); ++i) std::cout << (i ? "," : "") << csv_escape(t.columns[i]);
    std::cout << "\n";
    for (const auto& r : t.rows) {
      for (std::size_t i = 0; i < r.size(); ++i) std::cout << (i ? "," : "") << csv_escape(cell_text(r[i]));
      std::cout << "\n";
    }
  } else {
    print_table(t);
  }
}

}  // namespace

void add_query_command(CLI::App& app) {
  auto db = std::make_shared<std::string>();
  auto q = std::make_shared<ResultsQuery>();
  auto format = std::make_shared<std::string>("table");
  auto* c = app.add_subcommand("query", "Outcomes joined with their parameters (the results view, docs/catalog.md)");
  c->add_option("--db", *db, "catalog file")->required()->check(CLI::ExistingFile);
  c->add_option("--where", q->where, "SQL condition on the results view, e.g. \"phi > 0.62 AND regime = 'flow'\"");
  std::string defaults;
  for (const auto& col : default_result_columns()) defaults += (defaults.empty() ? "" : ",") + col;
  c->add_option("--columns", q->columns,
                "columns to show (default " + defaults + "; every column of the results view: docs/catalog.md)")
      ->delimiter(',');
  c->add_option("--format", *format, "table (with a units row), csv or json")
      ->check(CLI::IsMember({"table", "csv", "json"}));
  c->callback([=] { query(*db, *q, *format); });
}

}  // namespace jamfarm::app
