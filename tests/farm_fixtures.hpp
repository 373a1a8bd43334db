#pragma once
// What the farm, shard and MPI tests share: a tiny campaign, scratch
// catalogs, the outcome table that must not depend on how it was run, and a
// child process to kill.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "catalog/catalog_sql.hpp"
#include "catalog/catalog.hpp"
#include "scheduler/farm.hpp"

namespace jamfarm::testing {

namespace fs = std::filesystem;
using nlohmann::json;

// A tiny campaign: ~60 grains, 8 tasks of a second or two.
inline json tiny_spec() {
  return json::parse(R"({
    "name": "tiny", "geometry": {"lx": 5, "ly": 5, "lz": 3},
    "preparation": {"plates": {"kind": "lattice"}},
    "phi_calibration": {"mode": "fixed", "dV": -3.0},
    "protocols": {"creep": {"T_max": 3, "min_flow_time": 1}, "cycle": {"rate": 2e-3, "relax_max": 2}},
    "axes": {"phi": [0.58, 0.64], "sigma": [2e-3], "mu": [0.1], "seeds": 2}
  })");
}

inline std::string temp_path(const std::string& name, const std::string& ext) {
  return (fs::path(::testing::TempDir()) / ("jamfarm_" + name + "_" + std::to_string(getpid()) + ext)).string();
}

inline std::string temp_db(const std::string& name) {
  const std::string p = temp_path(name, ".db");
  for (const char* ext : {"", "-wal", "-shm"}) fs::remove(p + ext);
  return p;
}

// The outcomes that must not depend on threads, ranks, order or interruptions.
inline std::map<std::string, std::string> outcome_table(const std::string& db) {
  Catalog c(db, Catalog::Access::read_only);
  sql::Statement q(CatalogSql::db(c), "SELECT t.hash, o.json FROM tasks t JOIN outcomes o ON o.task_id = t.id");
  std::map<std::string, std::string> out;
  while (q.step()) {
    json o = json::parse(q.text(1));
    o.erase("wall_seconds");
    out[q.text(0)] = o.dump();
  }
  return out;
}

inline FarmReport run_farm(const json& spec, const std::string& db, int threads, Shard shard = {}) {
  Catalog c(db, Catalog::Access::read_write);
  FarmOptions o;
  o.threads = threads;
  o.code_version = "test";
  o.shard = shard;
  return run_campaign(parse_campaign(spec, "tiny.json"), c, o);
}

inline std::string integrity(const std::string& db) {
  Catalog c(db, Catalog::Access::read_only);
  sql::Statement ic(CatalogSql::db(c), "PRAGMA integrity_check");
  return ic.step() ? ic.text(0) : "no answer";
}

// `sh -c CMD` in a child process (output discarded); its pid.
inline pid_t launch(const std::string& cmd) {
  const pid_t pid = fork();
  if (pid == 0) {
    execl("/bin/sh", "sh", "-c", (cmd + " > /dev/null 2>&1").c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  return pid;
}

// Waits for a child; its exit code, or -1 when a signal ended it.
inline int wait_exit(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace jamfarm::testing
