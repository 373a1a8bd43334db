#include "catalog/snapshot.hpp"

#include "catalog/catalog_sql.hpp"

#include <cerrno>
#include <filesystem>
#include <signal.h>
#include <stdexcept>
#include <unistd.h>

#include "catalog/catalog.hpp"

namespace jamfarm {

namespace fs = std::filesystem;

void vacuum_into(const std::string& source, const std::string& target) {
  if (fs::exists(target)) throw std::invalid_argument(target + ": exists already");
  Catalog catalog(source, Catalog::Access::read_only);  // refuses what is not a jamfarm catalog
  std::lock_guard lock(CatalogSql::mutex(catalog));
  sql::Statement into(CatalogSql::db(catalog), "VACUUM INTO ?");
  into.bind(1, target);
  into.step();
}

namespace {

std::string host_name() {
  char name[256] = {};
  return ::gethostname(name, sizeof name - 1) == 0 ? std::string(name) : std::string("host");
}

// The copy is written next to the target under a name of this process's own
// (TARGET.tmp.HOST.PID), so that two snapshots at once (a periodic one still
// running when the final one starts) never write one file. Leftovers of this
// host's processes that are gone (killed hard) are removed.
std::string temporary_name(const std::string& target) {
  const fs::path dir = fs::path(target).parent_path().empty() ? fs::path(".") : fs::path(target).parent_path();
  const std::string stem = fs::path(target).filename().string() + ".tmp." + host_name() + ".";
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind(stem, 0) != 0) continue;
    const std::string pid = name.substr(stem.size());
    if (pid.empty() || pid.find_first_not_of("0123456789") != std::string::npos) continue;
    if (::kill(static_cast<pid_t>(std::stol(pid)), 0) != 0 && errno == ESRCH) fs::remove(entry.path(), ec);
  }
  return target + ".tmp." + host_name() + "." + std::to_string(::getpid());
}

}  // namespace

SnapshotReport snapshot_catalog(const std::string& source, const std::string& target) {
  const std::string tmp = temporary_name(target), prev = target + ".prev";
  fs::remove(tmp);
  try {
    vacuum_into(source, tmp);
    Catalog copy(tmp, Catalog::Access::read_only);  // schema and application id
    std::lock_guard lock(CatalogSql::mutex(copy));
    sql::Statement check(CatalogSql::db(copy), "PRAGMA quick_check");
    const std::string result = check.step() ? check.text(0) : "no answer";
    if (result != "ok") throw std::runtime_error(tmp + ": the copy fails its check: " + result);
  } catch (...) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw;
  }
  SnapshotReport r;
  r.bytes = static_cast<long long>(fs::file_size(tmp));
  if (fs::exists(target)) {
    fs::rename(target, prev);
    r.replaced = true;
  }
  fs::rename(tmp, target);
  return r;
}

}  // namespace jamfarm
