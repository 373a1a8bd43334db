#pragma once
// A fixed, hash-based share of a campaign's tasks (`jamfarm run --shard i/n`):
// task h belongs to shard i when content_hash64(h) mod n == i, so every shard
// of every run of the same spec holds the same tasks, whatever the order.
#include <cstdint>
#include <string>

namespace jamfarm {

struct Shard {
  int index = 0, count = 1;  // 0 <= index < count
  bool all() const { return count == 1; }
  bool holds(const std::string& task_hash) const;
  std::string text() const { return std::to_string(index) + "/" + std::to_string(count); }
};

// "i/n" with 0 <= i < n; a clear error naming the option otherwise.
Shard parse_shard(const std::string& text);

}  // namespace jamfarm
