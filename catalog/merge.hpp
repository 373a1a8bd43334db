#pragma once
// `jamfarm merge`: combines catalogs of one campaign (the shards of
// `jamfarm run --shard i/n`) into one. Safe to re-run: what is already there
// is left alone. Outcomes are deterministic, so the same task finished in two
// files must have the same outcome; when it does not, the target's is kept
// and the task is reported as a conflict.
#include <string>
#include <vector>

#include "catalog/catalog.hpp"

namespace jamfarm {

struct MergeReport {
  int added = 0;       // tasks new to the target
  int completed = 0;   // unfinished in the target, finished in the source
  int unchanged = 0;   // already as good in the target
  int checkpoints = 0; // later checkpoints of unfinished tasks taken over
  std::vector<std::string> conflicts;  // one line per task whose outcomes differ
};

MergeReport merge_catalog(Catalog& into, const std::string& source_path);

// Before anything is written (or a target file created): every source is a
// catalog of one and the same campaign, the target's when it exists. A
// clear error naming the first that is not.
void check_mergeable(const std::string& into, const std::vector<std::string>& source_paths);

}  // namespace jamfarm
