#include "catalog/slim.hpp"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <tuple>

#include "catalog/catalog.hpp"
#include "catalog/snapshot.hpp"

namespace jamfarm {

namespace {

// A time series' numbers to 6 significant digits: what its figures can show,
// a third of the text of full doubles.
void round_numbers(nlohmann::json& j) {
  if (j.is_number_float()) {
    char text[32];
    std::snprintf(text, sizeof text, "%.6g", j.get<double>());
    j = std::strtod(text, nullptr);
  } else if (j.is_array() || j.is_object()) {
    for (auto& x : j) round_numbers(x);
  }
}

// Every k-th entry of a list and its last, k the smallest that leaves at most
// `max_points` (0: all); true when it dropped any.
bool decimate(nlohmann::json& list, int max_points) {
  if (max_points <= 0 || !list.is_array()) return false;
  max_points = std::max(max_points, 2);  // the first and the last
  if (list.size() <= static_cast<std::size_t>(max_points)) return false;
  const std::size_t n = list.size(), k = (n - 1 + static_cast<std::size_t>(max_points) - 2) /
                                              static_cast<std::size_t>(max_points - 1);
  nlohmann::json kept = nlohmann::json::array();
  for (std::size_t i = 0; i + 1 < n; i += k) kept.push_back(list[i]);
  kept.push_back(list[n - 1]);
  list = std::move(kept);
  return true;
}

// The kept series to 6 digits and, when longer, to at most `max_points`
// rows (and cycle-curve points); returns how many were kept, and how many of
// them were decimated.
std::pair<std::int64_t, std::int64_t> round_series(sql::Db& db, int max_points) {
  std::vector<std::pair<std::int64_t, std::string>> rounded;
  std::int64_t decimated = 0;
  {
    sql::Statement q(db, "SELECT task_id, data FROM series");
    while (q.step()) {
      auto data = nlohmann::json::parse(q.text(1));
      bool fewer = decimate(data["rows"], max_points);
      if (data.contains("cycle_curve")) fewer = decimate(data["cycle_curve"], max_points) || fewer;
      decimated += fewer;
      round_numbers(data["rows"]);
      if (data.contains("cycle_curve")) round_numbers(data["cycle_curve"]);
      rounded.emplace_back(q.integer(0), data.dump());
    }
  }
  sql::Statement u(db, "UPDATE series SET data = ? WHERE task_id = ?");
  for (const auto& [task, data] : rounded) u.bind(1, data).bind(2, task).run();
  return {static_cast<std::int64_t>(rounded.size()), decimated};
}

// The series `jamfarm export` draws (aggregator/export.cpp): the first seed's
// run of each protocol at each point (Fig. S2, S3), and the first run of each
// regime that did not order (S11), first by phi, then seed, then task id.
constexpr const char* kDrawnSeries = R"SQL(
SELECT id FROM (SELECT t.id, row_number() OVER (PARTITION BY t.protocol, t.sigma, t.mu, t.phi
                                                ORDER BY t.seed, t.id) AS k
                FROM tasks t JOIN series s ON s.task_id = t.id) WHERE k = 1
UNION
SELECT id FROM (SELECT t.id, row_number() OVER (PARTITION BY t.sigma, t.mu, o.regime
                                                ORDER BY t.phi, t.seed, t.id) AS k
                FROM tasks t JOIN outcomes o ON o.task_id = t.id JOIN series s ON s.task_id = t.id
                WHERE t.protocol = 'creep' AND o.ordered = 0) WHERE k = 1
)SQL";

}  // namespace

SlimReport slim_copy(const std::string& source, const std::string& target, bool all_series, int series_points,
                     bool drop_checkpoints) {
  if (std::filesystem::exists(target))
    throw std::invalid_argument(target + ": exists already; slim writes a new file (remove it, or name another)");
  SlimReport r;
  r.bytes_before = static_cast<std::int64_t>(std::filesystem::file_size(source));
  vacuum_into(source, target);
  {
    sql::Db db(target, sql::Db::Mode::read_write);
    sql::Transaction t(db);
    if (drop_checkpoints) {
      db.exec("UPDATE tasks SET checkpoint = NULL, checkpoint_time = NULL "
              "WHERE status IN ('pending', 'running') AND checkpoint IS NOT NULL");
      r.checkpoints_dropped = db.changes();
    }
    // The row stays (its grain count prices the finished runs); the scene
    // goes, and is prepared again, to the same bytes, when a task starts on
    // it. Only a run that stopped mid-way (its checkpoint) keeps its scene.
    db.exec("UPDATE packings SET scene = '' WHERE scene <> '' AND hash NOT IN "
            "(SELECT packing_hash FROM tasks WHERE status IN ('pending', 'running') "
            "AND checkpoint IS NOT NULL)");
    r.packings_dropped = db.changes();
    db.exec("UPDATE tasks SET checkpoint = NULL, checkpoint_time = NULL "
            "WHERE status IN ('done', 'failed') AND checkpoint IS NOT NULL");
    r.checkpoints_dropped += db.changes();
    if (!all_series) {
      db.exec(std::string("DELETE FROM series WHERE task_id NOT IN (") + kDrawnSeries + ")");
      r.series_dropped = db.changes();
    }
    std::tie(r.series_rounded, r.series_decimated) = round_series(db, series_points);
    t.commit();
    db.exec("VACUUM");
  }
  r.bytes_after = static_cast<std::int64_t>(std::filesystem::file_size(target));
  return r;
}

}  // namespace jamfarm
