#include "catalog/merge.hpp"

#include "catalog/catalog_sql.hpp"

#include <filesystem>
#include <optional>

#include <sstream>

namespace jamfarm {

namespace {

// The columns of a table but `skip`, comma-separated, in schema order.
std::string columns_of(sql::Db& db, const std::string& table, const std::string& skip) {
  sql::Statement q(db, "SELECT name FROM pragma_table_info(?) WHERE name != ? ORDER BY cid");
  q.bind(1, table).bind(2, skip);
  std::string cols;
  while (q.step()) cols += (cols.empty() ? "" : ", ") + q.text(0);
  return cols;
}

// Rows of src.table whose `key` the target lacks are copied; rows with the
// same key must be identical in `value`, else they are conflicts. With
// `empty_is_absent` (a slim copy's packings), an empty value is one dropped:
// it conflicts with nothing, and the other file's value fills it.
void merge_keyed(sql::Db& db, const std::string& table, const std::string& key, const std::string& value,
                 const std::string& what, MergeReport& r, bool empty_is_absent = false) {
  const std::string both = empty_is_absent ? " AND m." + value + " <> '' AND s." + value + " <> ''" : "";
  sql::Statement diff(db, "SELECT s." + key + " FROM src." + table + " s JOIN main." + table + " m ON m." + key +
                              " = s." + key + " WHERE m." + value + " IS NOT s." + value + both);
  while (diff.step())
    r.conflicts.push_back(what + " " + diff.text(0) + ": differs between the files (kept the target's)");
  const std::string cols = columns_of(db, table, "id");
  db.exec("INSERT OR IGNORE INTO main." + table + "(" + cols + ") SELECT " + cols + " FROM src." + table +
          " ORDER BY rowid");
  if (empty_is_absent)
    db.exec("UPDATE main." + table + " SET " + value + " = (SELECT s." + value + " FROM src." + table + " s WHERE s." +
            key + " = main." + table + "." + key + ") WHERE " + value + " = '' AND " + key + " IN (SELECT " + key +
            " FROM src." + table + " WHERE " + value + " <> '')");
}

// The source catalog holds the target's campaign, and the target is not a shard.
void check_merge_source(Catalog& into, const std::string& source_path) {
  std::string source_name;
  {
    Catalog source(source_path, Catalog::Access::read_only);  // a clear error if it is not a catalog
    const auto name = source.campaign_name();
    if (!name) throw std::runtime_error(source_path + ": holds no campaign: nothing to merge");
    source_name = *name;
  }
  const auto target_name = into.campaign_name();
  if (target_name && *target_name != source_name)
    throw std::runtime_error(source_path + " holds campaign \"" + source_name + "\", " + into.path() +
                             " holds \"" + *target_name + "\": only catalogs of one campaign merge");
  if (into.shard() != "0/1")
    throw std::runtime_error(into.path() + " is shard " + into.shard() +
                             " of its campaign: merge into a new file or a whole-campaign catalog");

}

// The source catalog attached to the target's connection as "src", for the
// life of the object.
class AttachedSource {
 public:
  AttachedSource(sql::Db& db, const std::string& path) : db_(db) {
    sql::Statement attach(db, "ATTACH DATABASE ? AS src");
    attach.bind(1, path).run();
  }
  ~AttachedSource() {
    try {
      db_.exec("DETACH DATABASE src");
    } catch (...) {
    }
  }
  AttachedSource(const AttachedSource&) = delete;
  AttachedSource& operator=(const AttachedSource&) = delete;

 private:
  sql::Db& db_;
};

// The tasks by identity: new ones added with their results, ones the target
// has not finished completed (or given the later checkpoint), finished ones
// compared.
void merge_tasks(sql::Db& db, MergeReport& r) {
  const std::string task_cols = columns_of(db, "tasks", "id");
  const std::string outcome_cols = columns_of(db, "outcomes", "task_id");
  sql::Statement insert_task(db, "INSERT INTO main.tasks(" + task_cols + ") SELECT " + task_cols +
                                     " FROM src.tasks WHERE id = ?");
  sql::Statement copy_status(db,
                             "UPDATE main.tasks SET (status, attempts, host, started, finished, wall_seconds, error, "
                             "checkpoint, checkpoint_time) = (SELECT status, attempts, host, started, finished, "
                             "wall_seconds, error, checkpoint, checkpoint_time FROM src.tasks WHERE id = ?) WHERE id = ?");
  sql::Statement copy_checkpoint(db,
                                 "UPDATE main.tasks SET (checkpoint, checkpoint_time) = (SELECT checkpoint, "
                                 "checkpoint_time FROM src.tasks WHERE id = ?) WHERE id = ?");
  sql::Statement insert_outcome(db, "INSERT INTO main.outcomes(task_id, " + outcome_cols + ") SELECT ?, " +
                                        outcome_cols + " FROM src.outcomes WHERE task_id = ?");
  sql::Statement insert_series(db, "INSERT INTO main.series(task_id, data) SELECT ?, data FROM src.series WHERE task_id = ?");

  sql::Statement q(db,
                   "SELECT s.id, s.status, s.checkpoint_time, json_remove(so.json, '$.wall_seconds'), m.id, m.status, "
                   "m.checkpoint_time, json_remove(mo.json, '$.wall_seconds'), "
                   "s.protocol, s.phi, s.sigma, s.mu, s.seed, s.hash "
                   "FROM src.tasks s LEFT JOIN src.outcomes so ON so.task_id = s.id "
                   "LEFT JOIN main.tasks m ON m.hash = s.hash LEFT JOIN main.outcomes mo ON mo.task_id = m.id "
                   "ORDER BY s.id");
  // Outcomes are compared without their wall time, the one field that differs
  // between two runs of the same task.
  while (q.step()) {
    const std::int64_t sid = q.integer(0);
    const bool source_done = q.text(1) == "done" && !q.is_null(3);
    auto copy_results = [&](std::int64_t mid) {
      insert_outcome.bind(1, mid).bind(2, sid).run();
      insert_series.bind(1, mid).bind(2, sid).run();
    };
    if (q.is_null(4)) {  // new to the target
      insert_task.bind(1, sid).run();
      if (source_done) copy_results(db.last_insert_rowid());
      ++r.added;
      continue;
    }
    const std::int64_t mid = q.integer(4);
    const bool target_done = q.text(5) == "done" && !q.is_null(7);
    if (source_done && target_done) {
      if (q.text(3) == q.text(7)) {
        ++r.unchanged;
      } else {
        std::ostringstream os;
        os << "task " << q.text(13) << " (" << q.text(8) << ", phi " << q.real(9) << ", sigma " << q.real(10)
           << ", mu " << q.real(11) << ", seed " << q.integer(12) << "): outcomes differ (kept the target's)";
        r.conflicts.push_back(os.str());
      }
    } else if (source_done) {
      copy_status.bind(1, sid).bind(2, mid).run();
      copy_results(mid);
      ++r.completed;
    } else if (!target_done && !q.is_null(2) && (q.is_null(6) || q.real(2) > q.real(6))) {
      copy_checkpoint.bind(1, sid).bind(2, mid).run();
      ++r.checkpoints;
    } else {
      ++r.unchanged;
    }
  }
}

}  // namespace

void check_mergeable(const std::string& into, const std::vector<std::string>& source_paths) {
  std::optional<std::string> name, named_by;
  if (std::filesystem::exists(into)) {
    Catalog target(into, Catalog::Access::read_only);
    name = target.campaign_name();
    if (name) named_by = into;
  }
  for (const auto& path : source_paths) {
    Catalog source(path, Catalog::Access::read_only);  // a clear error if it is not a catalog
    const auto n = source.campaign_name();
    if (!n) throw std::runtime_error(path + ": holds no campaign: nothing to merge");
    if (name && *n != *name)
      throw std::runtime_error(path + " holds campaign \"" + *n + "\", " + *named_by + " holds \"" + *name +
                               "\": only catalogs of one campaign merge (nothing was merged)");
    if (!name) {
      name = n;
      named_by = path;
    }
  }
}

MergeReport merge_catalog(Catalog& into, const std::string& source_path) {
  check_merge_source(into, source_path);
  std::lock_guard lock(CatalogSql::mutex(into));
  sql::Db& db = CatalogSql::db(into);
  const AttachedSource attached(db, source_path);
  MergeReport r;
  sql::Transaction t(db);
  merge_keyed(db, "campaigns", "spec_hash", "spec", "campaign spec", r);
  merge_keyed(db, "calibrations", "hash", "result", "calibration", r);
  merge_keyed(db, "packings", "hash", "scene", "packing", r, /*empty_is_absent=*/true);
  merge_tasks(db, r);
  t.commit();
  return r;
}

}  // namespace jamfarm
