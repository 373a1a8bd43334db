#pragma once
// The SQLite store of one campaign: its spec (every version), the phi
// calibration, the prepared packings, the tasks with their status, and their
// outcomes and time series. Schema: docs/catalog.md. One writer per file: a
// Catalog serialises every call on its own mutex, so the threads of the farm
// share one.
#include <cstdint>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "catalog/sqlite.hpp"

namespace jamfarm {

struct TaskRecord {
  std::int64_t id = 0;
  std::string hash;          // of the canonical parameters: the run's identity
  std::string params;        // canonical JSON
  std::string protocol;      // creep, cycle, modulus
  std::string packing_hash;  // the prepared packing it starts from
  double phi = 0, sigma = 0, mu = 0;
  std::int64_t seed = 0;
  double priority = 0;       // expected cost: larger runs first
  std::string status;        // pending, running, done, failed
  int attempts = 0;
  std::string error;
};

// A task an adaptive round added, and why.
struct RoundTask {
  std::int64_t task = 0;
  int round = 0;
  std::string reason;
  std::string status;
};

// What a campaign has cost so far.
struct Spent {
  double particle_steps = 0;  // of the finished runs: engine steps x grains
  double core_hours = 0;      // wall time of every attempt, finished or not
  double finished_core_hours = 0;  // wall time of the finished runs (their rate: particle_steps / this)
  std::int64_t tasks = 0;     // in the catalog
};

// A finished run as the aggregator reads it: where, and its outcome (JSON).
struct FinishedRun {
  std::int64_t task = 0;
  std::string protocol;
  double phi = 0, sigma = 0, mu = 0;
  std::int64_t seed = 0;
  std::string outcome;    // outcomes.json
  double particle_steps = 0;  // engine steps x the packing's grains
  double wall_seconds = 0;
};

// A finished run's time series with what the figures label it by.
struct RunSeries {
  double phi = 0;
  std::int64_t seed = 0;
  std::string regime;
  bool ordered = false;
  std::string data;  // series.data (JSON)
};

struct StatusCount {
  double sigma, mu;
  std::string status;
  std::int64_t count;
};

class Catalog {
 public:
  static constexpr int kSchemaVersion = 1;
  static constexpr int kApplicationId = 0x4a464d31;  // "JFM1"

  enum class Access { read_only, read_write };
  // Creates the file if it does not exist (read_write only). A file written
  // by a newer schema, or not a jamfarm catalog, is a clear error.
  Catalog(const std::string& path, Access access);

  const std::string& path() const { return db_.path(); }

  // The campaign this catalog holds: its name is fixed by the first spec run
  // into it; later specs of the same name (extensions) are recorded too.
  void register_campaign(const std::string& name, const std::string& spec_json, const std::string& spec_hash,
                         const std::string& code_version);
  std::optional<std::string> campaign_name();
  std::optional<std::string> latest_spec();
  std::optional<std::string> first_spec();  // the spec that fixed the campaign's set-up

  std::optional<nlohmann::json> calibration(const std::string& hash);
  std::vector<nlohmann::json> calibrations();  // every stored result, oldest first
  void store_calibration(const std::string& hash, const std::string& params, const nlohmann::json& result);

  std::optional<std::string> packing(const std::string& hash);  // scene JSON
  void store_packing(const std::string& hash, const std::string& params, const std::string& scene_json,
                     const nlohmann::json& meta);

  // Inserts the tasks not yet known (by hash); returns how many were new.
  int add_tasks(const std::vector<TaskRecord>& tasks);
  // Tasks to run: pending, left running by a dead process, and failed ones when asked.
  std::vector<TaskRecord> runnable(bool retry_failed);
  std::vector<TaskRecord> tasks();
  void start(std::int64_t task, const std::string& host);
  void finish(std::int64_t task, const nlohmann::json& outcome, const nlohmann::json& series, double wall_seconds);
  void fail(std::int64_t task, const std::string& error, double wall_seconds);
  // wall_seconds: the run's time since its previous checkpoint (or its
  // start), added to the task's, so that a run stopped and resumed counts
  // every segment whose work the checkpoint keeps, as its particle-steps do.
  void store_checkpoint(std::int64_t task, const std::string& bytes, double sim_time, double wall_seconds = 0);
  std::optional<std::string> checkpoint(std::int64_t task);
  bool has_checkpoint(std::int64_t task);  // without reading it

  std::vector<StatusCount> status_counts();

  // The aggregator's reads. Finished runs ordered by sigma, mu, phi, seed,
  // protocol; the series of one protocol at (sigma, mu) ordered by phi, seed,
  // task (so the figures pick the same run in every copy of a catalog).
  std::vector<FinishedRun> finished_runs();
  std::vector<RunSeries> series_of(const std::string& protocol, double sigma, double mu);

  // Adaptive campaigns. A round's tasks, their reasons and the estimates it
  // was proposed from are stored in one transaction (a crash keeps all or none).
  int add_round(int round, const std::vector<TaskRecord>& tasks, const std::vector<std::string>& reasons,
                const nlohmann::json& summary);
  std::optional<int> last_round();
  std::vector<RoundTask> round_tasks();
  std::optional<nlohmann::json> round_summary(int round);
  Spent spent();

  // The share of the campaign this catalog holds ("0/1": all of it). The
  // first run fixes it; a run with another shard is an error, so shard
  // databases never mix.
  void claim_shard(const std::string& shard);
  std::string shard();
 private:
  // The raw SQL and its lock: for the catalog's own parts only (catalog_sql.hpp).
  friend struct CatalogSql;
  void create_schema();
  // Tables added after schema 1 was frozen (settings, adaptive rounds),
  // created on demand by a writer; readers of older files do without them.
  void ensure_later_tables();
  bool has_table(const char* name);
  std::string results_view_sql();  // the `results` view of this jamfarm (docs/catalog.md)
  sql::Db db_;
  std::mutex mutex_;
};

}  // namespace jamfarm
