#pragma once
// `jamfarm snapshot`: a consistent copy of a catalog, taken while a farm may be
// writing it, put in place only once it has been checked. For clusters: the
// catalog is written on node-local disk and snapshotted to shared storage
// every few minutes and at the end, so a job killed at its wall-time limit, or
// a node that fails, loses at most the time since the last snapshot.
#include <string>

namespace jamfarm {

struct SnapshotReport {
  bool replaced = false;  // an older snapshot was there (kept as <target>.prev)
  long long bytes = 0;
};

// Copies `source` with VACUUM INTO to `<target>.tmp` (a rollback-journal file,
// no WAL: safe on network filesystems), checks it (PRAGMA quick_check, and
// that it is a jamfarm catalog), then renames the old target to
// `<target>.prev` and the new file to `target`. On any failure the old target
// is untouched and the error names what failed.
SnapshotReport snapshot_catalog(const std::string& source, const std::string& target);

// VACUUM INTO `target` (which must not exist) from the catalog at `source`.
void vacuum_into(const std::string& source, const std::string& target);

}  // namespace jamfarm
