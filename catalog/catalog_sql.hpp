#pragma once
// The catalog's raw SQL connection and its lock, for the catalog's own parts
// (merge, snapshot, the results query) and for tests that break a catalog on
// purpose: included by catalog/*.cpp and tests/ only; everything else reads
// and writes through Catalog's named queries.
#include <mutex>

#include "catalog/catalog.hpp"

namespace jamfarm {

struct CatalogSql {
  static sql::Db& db(Catalog& c) { return c.db_; }
  static std::mutex& mutex(Catalog& c) { return c.mutex_; }
};

}  // namespace jamfarm
