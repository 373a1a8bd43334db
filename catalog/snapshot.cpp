#include "catalog/snapshot.hpp"

#include <filesystem>
#include <stdexcept>

#include "catalog/catalog.hpp"

namespace jamfarm {

namespace fs = std::filesystem;

void vacuum_into(const std::string& source, const std::string& target) {
  if (fs::exists(target)) throw std::invalid_argument(target + ": exists already");
  Catalog catalog(source, Catalog::Access::read_only);  // refuses what is not a jamfarm catalog
  std::lock_guard lock(catalog.mutex());
  sql::Statement into(catalog.db(), "VACUUM INTO ?");
  into.bind(1, target);
  into.step();
}

SnapshotReport snapshot_catalog(const std::string& source, const std::string& target) {
  const std::string tmp = target + ".tmp", prev = target + ".prev";
  fs::remove(tmp);  // a previous attempt's leftover
  try {
    vacuum_into(source, tmp);
    Catalog copy(tmp, Catalog::Access::read_only);  // schema and application id
    std::lock_guard lock(copy.mutex());
    sql::Statement check(copy.db(), "PRAGMA quick_check");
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
