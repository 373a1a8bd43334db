#include "catalog/catalog.hpp"

#include <chrono>
#include <ctime>
#include <filesystem>

namespace jamfarm {

namespace {
std::string now_utc() {
  const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return buf;
}

// Columns of `outcomes` copied from the outcome JSON (the rest stays in json).
const char* const kOutcomeColumns[] = {"regime", "v_s", "v_s_err", "eta", "eta_err", "t_jam", "censored", "t_end",
                                       "displacement", "strain", "residual", "runaway_time", "slip", "G", "G_err",
                                       "Z", "P", "K_t", "K_r", "U_n", "U_t", "sliding_fraction", "q6", "q6_max",
                                       "ordered", "steps", "sim_time", "stop_reason"};

void bind_json(sql::Statement& s, int i, const nlohmann::json& v) {
  if (v.is_null()) s.bind_null(i);
  else if (v.is_boolean()) s.bind(i, static_cast<std::int64_t>(v.get<bool>()));
  else if (v.is_number_integer()) s.bind(i, v.get<std::int64_t>());
  else if (v.is_number()) s.bind(i, v.get<double>());
  else if (v.is_string()) s.bind(i, v.get<std::string>());
  else s.bind(i, v.dump());
}

TaskRecord read_task(sql::Statement& s) {
  TaskRecord t;
  t.id = s.integer(0);
  t.hash = s.text(1);
  t.params = s.text(2);
  t.protocol = s.text(3);
  t.packing_hash = s.text(4);
  t.phi = s.real(5);
  t.sigma = s.real(6);
  t.mu = s.real(7);
  t.seed = s.integer(8);
  t.priority = s.real(9);
  t.status = s.text(10);
  t.attempts = static_cast<int>(s.integer(11));
  t.error = s.text(12);
  return t;
}
const char* const kTaskColumns =
    "id, hash, params, protocol, packing_hash, phi, sigma, mu, seed, priority, status, attempts, coalesce(error, '')";
}  // namespace

Catalog::Catalog(const std::string& path, Access access)
    : db_(path, access == Access::read_only ? sql::Db::Mode::read_only : sql::Db::Mode::create) {
  // An empty file (just created) gets the schema; anything else must be ours.
  auto pragma = [&](const char* q) {  // statements finished at once: no read transaction stays open
    sql::Statement s(db_, q);
    s.step();
    return s.integer(0);
  };
  std::int64_t id = 0;
  try {
    id = pragma("PRAGMA application_id");
  } catch (const sql::SqliteError& e) {
    if ((e.code & 0xff) == SQLITE_NOTADB)
      throw std::runtime_error(path + ": not a jamfarm catalog (not an SQLite file at all)");
    throw;
  }
  const auto version = pragma("PRAGMA user_version");
  const bool empty = pragma("SELECT count(*) FROM sqlite_master") == 0;
  if (empty && id == 0) {
    if (access == Access::read_only) throw std::runtime_error(path + ": empty file, not a jamfarm catalog");
    create_schema();
    return;
  }
  if (id != kApplicationId)
    throw std::runtime_error(path + ": not a jamfarm catalog (SQLite application_id " + std::to_string(id) + ")");
  if (version > kSchemaVersion)
    throw std::runtime_error(path + ": written by a newer jamfarm (catalog schema " + std::to_string(version) +
                             ", this jamfarm reads up to " + std::to_string(kSchemaVersion) + ")");
  if (access == Access::read_write) {
    db_.exec("PRAGMA journal_mode=WAL; PRAGMA synchronous=NORMAL;");
    ensure_later_tables();
  } else {
    // A reader of a file an older jamfarm wrote sees today's view too (a
    // temporary one, in memory: the file is not touched).
    db_.exec("CREATE TEMP VIEW results AS " + results_view_sql());
  }
  db_.exec("PRAGMA foreign_keys=ON");
}

void Catalog::ensure_later_tables() {
  db_.exec("CREATE TABLE IF NOT EXISTS settings (key TEXT PRIMARY KEY, value TEXT NOT NULL)");
  // Adaptive campaigns: each round, and the round and reason of every task it added.
  db_.exec(R"SQL(
CREATE TABLE IF NOT EXISTS rounds (
  round INTEGER PRIMARY KEY,
  summary TEXT NOT NULL,             -- the estimates the round was proposed from (JSON)
  created TEXT NOT NULL
);
CREATE TABLE IF NOT EXISTS task_rounds (
  task_id INTEGER PRIMARY KEY REFERENCES tasks(id),
  round INTEGER NOT NULL,
  reason TEXT NOT NULL
);
)SQL");
  // The results view of today's jamfarm replaces a file's older one.
  sql::Statement has(db_, "SELECT count(*) FROM pragma_table_info('results') WHERE name = 'wall_slip'");
  has.step();
  if (has.integer(0) == 0) db_.exec("DROP VIEW IF EXISTS results; CREATE VIEW results AS " + results_view_sql());
}

std::string Catalog::results_view_sql() {
  // The round and reason of each run (NULL for grid campaigns, and in files
  // without the adaptive tables), and the outcome fields added since schema 1
  // (NULL for older runs).
  const bool rounds = has_table("task_rounds");
  return std::string(
             "SELECT t.id AS task, t.protocol, t.phi, t.sigma, t.mu, t.seed, t.attempts, t.wall_seconds, ") +
         (rounds ? "r.round, r.reason, " : "NULL AS round, NULL AS reason, ") +
         "o.*, "
         "json_extract(o.json, '$.solid_fraction_max') AS solid_fraction_max, "
         "json_extract(o.json, '$.layer_solid_max') AS layer_solid_max, "
         "json_extract(o.json, '$.ordered_at') AS ordered_at, "
         "json_extract(o.json, '$.profile.wall_slip') AS wall_slip "
         "FROM tasks t JOIN outcomes o ON o.task_id = t.id" +
         (rounds ? " LEFT JOIN task_rounds r ON r.task_id = t.id" : "");
}

void Catalog::create_schema() {
  db_.exec("PRAGMA journal_mode=WAL; PRAGMA synchronous=NORMAL; PRAGMA foreign_keys=ON;");
  sql::Transaction t(db_);
  db_.exec(R"SQL(
CREATE TABLE campaigns (
  id INTEGER PRIMARY KEY,
  name TEXT NOT NULL,
  spec TEXT NOT NULL,                -- canonical spec, every default filled in
  spec_hash TEXT NOT NULL UNIQUE,
  code_version TEXT NOT NULL,
  created TEXT NOT NULL
);
CREATE TABLE calibrations (
  hash TEXT PRIMARY KEY,             -- of geometry, model, preparation, calibration spec
  params TEXT NOT NULL,
  result TEXT NOT NULL,              -- n_max, dV, phi_nominal_max, probes
  created TEXT NOT NULL
);
CREATE TABLE packings (
  hash TEXT PRIMARY KEY,             -- of geometry, model, preparation, dV, phi, seed
  params TEXT NOT NULL,
  scene TEXT NOT NULL,               -- jamfarm JSON scene (docs/scene-format.md)
  grains INTEGER, phi REAL, phi_nominal REAL, pressure REAL, Z REAL, steps INTEGER,
  created TEXT NOT NULL
);
CREATE TABLE tasks (
  id INTEGER PRIMARY KEY,
  hash TEXT NOT NULL UNIQUE,         -- of the canonical parameters: the run's identity
  params TEXT NOT NULL,
  protocol TEXT NOT NULL,
  packing_hash TEXT NOT NULL,
  phi REAL NOT NULL, sigma REAL NOT NULL, mu REAL NOT NULL, seed INTEGER NOT NULL,
  priority REAL NOT NULL,
  status TEXT NOT NULL DEFAULT 'pending' CHECK (status IN ('pending', 'running', 'done', 'failed')),
  attempts INTEGER NOT NULL DEFAULT 0,
  host TEXT, started TEXT, finished TEXT, wall_seconds REAL,
  error TEXT,
  checkpoint BLOB, checkpoint_time REAL
);
CREATE INDEX tasks_status ON tasks(status);
CREATE INDEX tasks_point ON tasks(sigma, mu, phi);
CREATE TABLE outcomes (
  task_id INTEGER PRIMARY KEY REFERENCES tasks(id),   -- one outcome per task, by constraint
  regime TEXT, v_s REAL, v_s_err REAL, eta REAL, eta_err REAL,
  t_jam REAL, censored INTEGER, t_end REAL, displacement REAL, strain REAL, residual REAL, runaway_time REAL,
  slip REAL, G REAL, G_err REAL,
  Z REAL, P REAL, K_t REAL, K_r REAL, U_n REAL, U_t REAL, sliding_fraction REAL,
  q6 REAL, q6_max REAL, ordered INTEGER,
  steps INTEGER, sim_time REAL, stop_reason TEXT,
  json TEXT NOT NULL                 -- the whole outcome (run-one --json)
);
CREATE TABLE series (
  task_id INTEGER PRIMARY KEY REFERENCES tasks(id),
  data TEXT NOT NULL                 -- {"columns": [...], "rows": [[...], ...]}, decimated
);
)SQL");
  db_.exec("PRAGMA application_id = " + std::to_string(kApplicationId) + "; PRAGMA user_version = " +
           std::to_string(kSchemaVersion) + ";");
  ensure_later_tables();
  t.commit();
}

void Catalog::register_campaign(const std::string& name, const std::string& spec_json, const std::string& spec_hash,
                                const std::string& code_version) {
  std::lock_guard lock(mutex_);
  sql::Statement q(db_, "SELECT DISTINCT name FROM campaigns");
  while (q.step())
    if (q.text(0) != name)
      throw std::runtime_error(db_.path() + " holds campaign \"" + q.text(0) + "\", not \"" + name +
                               "\": use another --db for a different campaign");
  sql::Statement ins(db_,
                     "INSERT OR IGNORE INTO campaigns(name, spec, spec_hash, code_version, created) "
                     "VALUES (?, ?, ?, ?, ?)");
  ins.bind(1, name).bind(2, spec_json).bind(3, spec_hash).bind(4, code_version).bind(5, now_utc()).run();
}

std::optional<std::string> Catalog::campaign_name() {
  std::lock_guard lock(mutex_);
  sql::Statement q(db_, "SELECT name FROM campaigns ORDER BY id LIMIT 1");
  if (!q.step()) return std::nullopt;
  return q.text(0);
}

std::optional<std::string> Catalog::latest_spec() {
  std::lock_guard lock(mutex_);
  sql::Statement q(db_, "SELECT spec FROM campaigns ORDER BY id DESC LIMIT 1");
  if (!q.step()) return std::nullopt;
  return q.text(0);
}

std::optional<std::string> Catalog::first_spec() {
  std::lock_guard lock(mutex_);
  sql::Statement q(db_, "SELECT spec FROM campaigns ORDER BY id LIMIT 1");
  if (!q.step()) return std::nullopt;
  return q.text(0);
}

std::optional<nlohmann::json> Catalog::calibration(const std::string& hash) {
  std::lock_guard lock(mutex_);
  sql::Statement q(db_, "SELECT result FROM calibrations WHERE hash = ?");
  q.bind(1, hash);
  if (!q.step()) return std::nullopt;
  return nlohmann::json::parse(q.text(0));
}

std::vector<nlohmann::json> Catalog::calibrations() {
  std::lock_guard lock(mutex_);
  sql::Statement q(db_, "SELECT result FROM calibrations ORDER BY created, hash");
  std::vector<nlohmann::json> out;
  while (q.step()) out.push_back(nlohmann::json::parse(q.text(0)));
  return out;
}

void Catalog::store_calibration(const std::string& hash, const std::string& params, const nlohmann::json& result) {
  std::lock_guard lock(mutex_);
  sql::Statement ins(db_, "INSERT OR IGNORE INTO calibrations(hash, params, result, created) VALUES (?, ?, ?, ?)");
  ins.bind(1, hash).bind(2, params).bind(3, result.dump()).bind(4, now_utc()).run();
}

std::optional<std::string> Catalog::packing(const std::string& hash) {
  std::lock_guard lock(mutex_);
  // An empty scene is one a slim copy dropped (its row keeps the grain count
  // the cost accounting needs): prepared again when a task needs it.
  sql::Statement q(db_, "SELECT scene FROM packings WHERE hash = ? AND scene <> ''");
  q.bind(1, hash);
  if (!q.step()) return std::nullopt;
  return q.text(0);
}

void Catalog::store_packing(const std::string& hash, const std::string& params, const std::string& scene_json,
                            const nlohmann::json& meta) {
  std::lock_guard lock(mutex_);
  sql::Statement ins(db_,
                     "INSERT INTO packings(hash, params, scene, grains, phi, phi_nominal, pressure, Z, "
                     "steps, created) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?) "
                     "ON CONFLICT(hash) DO UPDATE SET scene = excluded.scene WHERE packings.scene = ''");
  ins.bind(1, hash).bind(2, params).bind(3, scene_json);
  bind_json(ins, 4, meta.value("grains", nlohmann::json()));
  bind_json(ins, 5, meta.value("phi", nlohmann::json()));
  bind_json(ins, 6, meta.value("phi_nominal", nlohmann::json()));
  bind_json(ins, 7, meta.value("pressure", nlohmann::json()));
  bind_json(ins, 8, meta.value("Z", nlohmann::json()));
  bind_json(ins, 9, meta.value("steps", nlohmann::json()));
  ins.bind(10, now_utc()).run();
}

int Catalog::add_tasks(const std::vector<TaskRecord>& tasks) {
  std::lock_guard lock(mutex_);
  sql::Transaction t(db_);
  sql::Statement ins(db_,
                     "INSERT OR IGNORE INTO tasks(hash, params, protocol, packing_hash, phi, sigma, mu, seed, "
                     "priority) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?)");
  int added = 0;
  for (const TaskRecord& r : tasks) {
    ins.bind(1, r.hash).bind(2, r.params).bind(3, r.protocol).bind(4, r.packing_hash).bind(5, r.phi);
    ins.bind(6, r.sigma).bind(7, r.mu).bind(8, r.seed).bind(9, r.priority);
    ins.run();
    added += db_.changes();
  }
  t.commit();
  return added;
}

std::vector<TaskRecord> Catalog::runnable(bool retry_failed) {
  std::lock_guard lock(mutex_);
  sql::Statement q(db_, std::string("SELECT ") + kTaskColumns + " FROM tasks WHERE status IN ('pending', 'running'" +
                            (retry_failed ? ", 'failed'" : "") + ") ORDER BY priority DESC, id");
  std::vector<TaskRecord> out;
  while (q.step()) out.push_back(read_task(q));
  return out;
}

std::vector<TaskRecord> Catalog::tasks() {
  std::lock_guard lock(mutex_);
  sql::Statement q(db_, std::string("SELECT ") + kTaskColumns + " FROM tasks ORDER BY id");
  std::vector<TaskRecord> out;
  while (q.step()) out.push_back(read_task(q));
  return out;
}

void Catalog::start(std::int64_t task, const std::string& host) {
  std::lock_guard lock(mutex_);
  sql::Statement u(db_,
                   "UPDATE tasks SET status = 'running', attempts = attempts + 1, host = ?, started = ?, "
                   "error = NULL WHERE id = ?");
  u.bind(1, host).bind(2, now_utc()).bind(3, task).run();
}

void Catalog::finish(std::int64_t task, const nlohmann::json& o, const nlohmann::json& series, double wall_seconds) {
  std::lock_guard lock(mutex_);
  sql::Transaction t(db_);
  std::string cols = "task_id", marks = "?";
  for (const char* c : kOutcomeColumns) {
    cols += std::string(", ") + c;
    marks += ", ?";
  }
  sql::Statement ins(db_, "INSERT INTO outcomes(" + cols + ", json) VALUES (" + marks + ", ?)");
  int i = 1;
  ins.bind(i++, task);
  for (const char* c : kOutcomeColumns) bind_json(ins, i++, o.value(c, nlohmann::json()));
  ins.bind(i, o.dump());
  ins.run();
  sql::Statement s(db_, "INSERT INTO series(task_id, data) VALUES (?, ?)");
  s.bind(1, task).bind(2, series.dump()).run();
  sql::Statement u(db_,
                   "UPDATE tasks SET status = 'done', finished = ?, wall_seconds = coalesce(wall_seconds, 0) + ?, "
                   "checkpoint = NULL, checkpoint_time = NULL WHERE id = ?");
  u.bind(1, now_utc()).bind(2, wall_seconds).bind(3, task).run();
  t.commit();
}

void Catalog::fail(std::int64_t task, const std::string& error, double wall_seconds) {
  std::lock_guard lock(mutex_);
  sql::Statement u(db_,
                   "UPDATE tasks SET status = 'failed', finished = ?, error = ?, "
                   "wall_seconds = coalesce(wall_seconds, 0) + ? WHERE id = ?");
  u.bind(1, now_utc()).bind(2, error).bind(3, wall_seconds).bind(4, task).run();
}

void Catalog::store_checkpoint(std::int64_t task, const std::string& bytes, double sim_time, double wall_seconds) {
  std::lock_guard lock(mutex_);
  sql::Statement u(db_,
                   "UPDATE tasks SET checkpoint = ?, checkpoint_time = ?, wall_seconds = coalesce(wall_seconds, 0) + ? "
                   "WHERE id = ?");
  u.bind_blob(1, bytes).bind(2, sim_time).bind(3, wall_seconds).bind(4, task).run();
}

std::optional<std::string> Catalog::checkpoint(std::int64_t task) {
  std::lock_guard lock(mutex_);
  sql::Statement q(db_, "SELECT checkpoint FROM tasks WHERE id = ? AND checkpoint IS NOT NULL");
  q.bind(1, task);
  if (!q.step()) return std::nullopt;
  return q.blob(0);
}

bool Catalog::has_checkpoint(std::int64_t task) {
  std::lock_guard lock(mutex_);
  sql::Statement q(db_, "SELECT 1 FROM tasks WHERE id = ? AND checkpoint IS NOT NULL");
  q.bind(1, task);
  return q.step();
}

std::vector<StatusCount> Catalog::status_counts() {
  std::lock_guard lock(mutex_);
  sql::Statement q(db_, "SELECT sigma, mu, status, count(*) FROM tasks GROUP BY sigma, mu, status ORDER BY sigma, mu");
  std::vector<StatusCount> out;
  while (q.step()) out.push_back({q.real(0), q.real(1), q.text(2), q.integer(3)});
  return out;
}

int Catalog::add_round(int round, const std::vector<TaskRecord>& tasks, const std::vector<std::string>& reasons,
                       const nlohmann::json& summary) {
  std::lock_guard lock(mutex_);
  sql::Transaction t(db_);
  sql::Statement r(db_, "INSERT INTO rounds(round, summary, created) VALUES (?, ?, ?)");
  r.bind(1, round).bind(2, summary.dump()).bind(3, now_utc()).run();
  sql::Statement ins(db_,
                     "INSERT OR IGNORE INTO tasks(hash, params, protocol, packing_hash, phi, sigma, mu, seed, "
                     "priority) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?)");
  sql::Statement tag(db_,
                     "INSERT OR IGNORE INTO task_rounds(task_id, round, reason) "
                     "SELECT id, ?, ? FROM tasks WHERE hash = ?");
  int added = 0;
  for (std::size_t k = 0; k < tasks.size(); ++k) {
    const TaskRecord& x = tasks[k];
    ins.bind(1, x.hash).bind(2, x.params).bind(3, x.protocol).bind(4, x.packing_hash).bind(5, x.phi);
    ins.bind(6, x.sigma).bind(7, x.mu).bind(8, x.seed).bind(9, x.priority);
    ins.run();
    added += db_.changes();
    tag.bind(1, round).bind(2, reasons.at(k)).bind(3, x.hash).run();
  }
  t.commit();
  return added;
}

std::optional<int> Catalog::last_round() {
  std::lock_guard lock(mutex_);
  if (!has_table("rounds")) return std::nullopt;
  sql::Statement q(db_, "SELECT max(round) FROM rounds");
  if (!q.step() || q.is_null(0)) return std::nullopt;
  return static_cast<int>(q.integer(0));
}

std::vector<RoundTask> Catalog::round_tasks() {
  std::lock_guard lock(mutex_);
  std::vector<RoundTask> out;
  if (!has_table("task_rounds")) return out;
  sql::Statement q(db_,
                   "SELECT r.task_id, r.round, r.reason, t.status FROM task_rounds r JOIN tasks t ON t.id = r.task_id "
                   "ORDER BY r.round, r.task_id");
  while (q.step()) out.push_back({q.integer(0), static_cast<int>(q.integer(1)), q.text(2), q.text(3)});
  return out;
}

std::optional<nlohmann::json> Catalog::round_summary(int round) {
  std::lock_guard lock(mutex_);
  if (!has_table("rounds")) return std::nullopt;
  sql::Statement q(db_, "SELECT summary FROM rounds WHERE round = ?");
  q.bind(1, round);
  if (!q.step()) return std::nullopt;
  return nlohmann::json::parse(q.text(0));
}

Spent Catalog::spent() {
  std::lock_guard lock(mutex_);
  Spent s;
  // Particle-steps of every finished run: its engine steps times its
  // packing's grains (the plates' grains, a few percent more, not counted).
  sql::Statement q(db_,
                   "SELECT coalesce(sum(o.steps * p.grains), 0), coalesce(sum(t.wall_seconds), 0), count(*), "
                   "coalesce(sum(CASE WHEN o.task_id IS NOT NULL THEN t.wall_seconds END), 0) "
                   "FROM tasks t LEFT JOIN outcomes o ON o.task_id = t.id LEFT JOIN packings p ON p.hash = t.packing_hash");
  q.step();
  s.particle_steps = q.real(0);
  s.core_hours = q.real(1) / 3600.0;
  s.tasks = q.integer(2);
  s.finished_core_hours = q.real(3) / 3600.0;
  return s;
}

std::vector<FinishedRun> Catalog::finished_runs() {
  std::lock_guard lock(mutex_);
  sql::Statement q(db_,
                   "SELECT t.id, t.protocol, t.phi, t.sigma, t.mu, t.seed, o.json, coalesce(o.steps * p.grains, 0), "
                   "coalesce(t.wall_seconds, 0) FROM tasks t JOIN outcomes o ON o.task_id = t.id "
                   "LEFT JOIN packings p ON p.hash = t.packing_hash ORDER BY t.sigma, t.mu, t.phi, t.seed, t.protocol");
  std::vector<FinishedRun> out;
  while (q.step())
    out.push_back({q.integer(0), q.text(1), q.real(2), q.real(3), q.real(4), q.integer(5), q.text(6), q.real(7),
                   q.real(8)});
  return out;
}

std::vector<RunSeries> Catalog::series_of(const std::string& protocol, double sigma, double mu) {
  std::lock_guard lock(mutex_);
  sql::Statement q(db_,
                   "SELECT t.phi, t.seed, coalesce(o.regime, ''), coalesce(o.ordered, 0), s.data FROM tasks t "
                   "JOIN outcomes o ON o.task_id = t.id JOIN series s ON s.task_id = t.id "
                   "WHERE t.protocol = ? AND t.sigma = ? AND t.mu = ? ORDER BY t.phi, t.seed, t.id");
  q.bind(1, protocol).bind(2, sigma).bind(3, mu);
  std::vector<RunSeries> out;
  while (q.step()) out.push_back({q.real(0), q.integer(1), q.text(2), q.integer(3) != 0, q.text(4)});
  return out;
}

bool Catalog::has_table(const char* name) {
  sql::Statement has(db_, "SELECT count(*) FROM sqlite_master WHERE name = ?");
  has.bind(1, std::string(name));
  has.step();
  return has.integer(0) > 0;
}

void Catalog::claim_shard(const std::string& shard) {
  std::lock_guard lock(mutex_);
  sql::Transaction t(db_);
  sql::Statement q(db_, "SELECT value FROM settings WHERE key = 'shard'");
  if (q.step()) {
    if (q.text(0) != shard)
      throw std::runtime_error(db_.path() + " holds shard " + q.text(0) + " of its campaign, not " + shard +
                               (shard == "0/1" ? " (all of it): run it with --shard " + q.text(0) +
                                                     ", or merge the shards into another file with jamfarm merge"
                                               : ": use one database per shard"));
    return;
  }
  sql::Statement ins(db_, "INSERT INTO settings(key, value) VALUES ('shard', ?)");
  ins.bind(1, shard).run();
  t.commit();
}

std::string Catalog::shard() {
  std::lock_guard lock(mutex_);
  // A read-only open of a catalog never written since settings existed has no table.
  if (!has_table("settings")) return "0/1";
  sql::Statement q(db_, "SELECT value FROM settings WHERE key = 'shard'");
  return q.step() ? q.text(0) : "0/1";
}

}  // namespace jamfarm
