#include "catalog/sqlite.hpp"

#include <cstdio>
#include <filesystem>

namespace jamfarm::sql {

namespace {

sqlite3* open(const std::string& name, int flags, const std::string& path) {
  sqlite3* db = nullptr;
  const int rc = sqlite3_open_v2(name.c_str(), &db, flags, nullptr);
  if (rc != SQLITE_OK) {
    const std::string msg = db ? sqlite3_errmsg(db) : sqlite3_errstr(rc);
    sqlite3_close(db);
    throw SqliteError(path + ": cannot open the catalog: " + msg, rc);
  }
  sqlite3_extended_result_codes(db, 1);
  return db;
}

// Whether a read works: a WAL file on read-only media without its -shm
// cannot even be read (SQLite must create the -shm).
bool readable(sqlite3* db) {
  return sqlite3_exec(db, "SELECT count(*) FROM sqlite_master", nullptr, nullptr, nullptr) == SQLITE_OK;
}

std::string uri_escaped(const std::string& path) {
  std::string out;
  for (char c : path) {
    if (c == '%' || c == '?' || c == '#') {
      char hex[4];
      std::snprintf(hex, sizeof hex, "%%%02X", static_cast<unsigned char>(c));
      out += hex;
    } else {
      out += c;
    }
  }
  return out;
}

}  // namespace

Db::Db(const std::string& path, Mode mode) : path_(path) {
  int flags = SQLITE_OPEN_NOMUTEX;  // the catalog serialises its own access
  flags |= mode == Mode::read_only ? SQLITE_OPEN_READONLY
                                   : (SQLITE_OPEN_READWRITE | (mode == Mode::create ? SQLITE_OPEN_CREATE : 0));
  db_ = open(path, flags, path);
  if (mode == Mode::read_only && !readable(db_)) {
    // Read-only media (a CD, a read-only mount, an archive): with no -wal
    // file beside it (or an empty one, as readers leave), the file holds
    // everything and nobody can be writing it, so it is read as immutable.
    // With a -wal but no -shm, the -wal's transactions could not be read: say
    // so rather than show less.
    sqlite3_close(db_);
    db_ = nullptr;
    const std::string wal = path + "-wal";
    if (std::filesystem::exists(wal) && std::filesystem::file_size(wal) > 0)
      throw SqliteError(path + ": cannot be read here (read-only media, its -wal file without the -shm one): copy "
                               "it to a writable place, or copy its -shm file beside it",
                        SQLITE_CANTOPEN);
    db_ = open("file:" + uri_escaped(path) + "?immutable=1", flags | SQLITE_OPEN_URI, path);
  }
  sqlite3_busy_timeout(db_, 10000);
}

Db::~Db() { sqlite3_close(db_); }

void Db::fail(const std::string& doing, int code) const {
  throw SqliteError(path_ + ": " + doing + ": " + sqlite3_errmsg(db_), code);
}

void Db::exec(const std::string& sql) {
  char* err = nullptr;
  const int rc = sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &err);
  if (rc != SQLITE_OK) {
    const std::string msg = err ? err : sqlite3_errstr(rc);
    sqlite3_free(err);
    throw SqliteError(path_ + ": " + msg + " (in: " + sql.substr(0, 80) + ")", rc);
  }
}

Statement::Statement(Db& db, const std::string& sql) : db_(db) {
  const int rc = sqlite3_prepare_v2(db.handle(), sql.c_str(), -1, &stmt_, nullptr);
  if (rc != SQLITE_OK) db.fail("cannot prepare \"" + sql.substr(0, 80) + "\"", rc);
}

Statement::~Statement() { sqlite3_finalize(stmt_); }

Statement& Statement::bind(int i, double v) {
  if (const int rc = sqlite3_bind_double(stmt_, i, v); rc != SQLITE_OK) db_.fail("bind", rc);
  return *this;
}
Statement& Statement::bind(int i, std::int64_t v) {
  if (const int rc = sqlite3_bind_int64(stmt_, i, v); rc != SQLITE_OK) db_.fail("bind", rc);
  return *this;
}
Statement& Statement::bind(int i, const std::string& v) {
  if (const int rc = sqlite3_bind_text(stmt_, i, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT);
      rc != SQLITE_OK)
    db_.fail("bind", rc);
  return *this;
}
Statement& Statement::bind(int i, const std::optional<double>& v) { return v ? bind(i, *v) : bind_null(i); }
Statement& Statement::bind_null(int i) {
  if (const int rc = sqlite3_bind_null(stmt_, i); rc != SQLITE_OK) db_.fail("bind", rc);
  return *this;
}
Statement& Statement::bind_blob(int i, const std::string& bytes) {
  if (const int rc = sqlite3_bind_blob(stmt_, i, bytes.data(), static_cast<int>(bytes.size()), SQLITE_TRANSIENT);
      rc != SQLITE_OK)
    db_.fail("bind", rc);
  return *this;
}

bool Statement::step() {
  const int rc = sqlite3_step(stmt_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  const int code = rc;
  sqlite3_reset(stmt_);
  db_.fail("statement failed", code);
}

void Statement::reset() {
  sqlite3_reset(stmt_);
  sqlite3_clear_bindings(stmt_);
}

void Statement::run() {
  while (step()) {
  }
  reset();
}

std::string Statement::text(int i) const {
  const auto* p = reinterpret_cast<const char*>(sqlite3_column_text(stmt_, i));
  return p ? std::string(p, static_cast<std::size_t>(sqlite3_column_bytes(stmt_, i))) : std::string();
}

std::string Statement::blob(int i) const {
  const auto* p = static_cast<const char*>(sqlite3_column_blob(stmt_, i));
  return p ? std::string(p, static_cast<std::size_t>(sqlite3_column_bytes(stmt_, i))) : std::string();
}

Transaction::Transaction(Db& db) : db_(db) { db_.exec("BEGIN IMMEDIATE"); }

Transaction::~Transaction() {
  if (open_) sqlite3_exec(db_.handle(), "ROLLBACK", nullptr, nullptr, nullptr);
}

void Transaction::commit() {
  db_.exec("COMMIT");
  open_ = false;
}

}  // namespace jamfarm::sql
