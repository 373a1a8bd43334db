#pragma once
// One writer per catalog: an exclusive lock (flock) on "<catalog>.lock",
// held by `run`, `resume` and `merge` for as long as they write. A second
// writer is refused with the holder named (host, pid, since when); the lock
// dies with its process, so a run killed with -9 leaves nothing to clean up.
// (flock is local to a host: on a network filesystem two hosts may not see
// each other's locks; docs/cluster.md keeps catalogs on one node.)
#include <optional>
#include <string>

namespace jamfarm {

class WriterLock {
 public:
  // Throws std::runtime_error naming the holder when another process writes.
  explicit WriterLock(const std::string& catalog_path);
  ~WriterLock();
  WriterLock(const WriterLock&) = delete;
  WriterLock& operator=(const WriterLock&) = delete;
  const std::string& path() const { return path_; }
  // Who writes the catalog now ("jamfarm pid 123 on host since ..."), or
  // nothing when no process holds the lock (tasks it left running are stale).
  static std::optional<std::string> holder(const std::string& catalog_path);

 private:
  std::string path_;
  int fd_ = -1;
};

}  // namespace jamfarm
