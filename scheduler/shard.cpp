#include "scheduler/shard.hpp"

#include <stdexcept>

#include "scheduler/tasks.hpp"

namespace jamfarm {

bool Shard::holds(const std::string& task_hash) const {
  return all() || content_hash64(task_hash) % static_cast<std::uint64_t>(count) == static_cast<std::uint64_t>(index);
}

Shard parse_shard(const std::string& text) {
  const auto bad = [&] {
    return std::invalid_argument("--shard: \"" + text + "\": expected i/n with integers 0 <= i < n (e.g. 0/4)");
  };
  const auto slash = text.find('/');
  if (slash == std::string::npos || slash == 0 || slash + 1 == text.size()) throw bad();
  Shard s;
  try {
    std::size_t a = 0, b = 0;
    s.index = std::stoi(text.substr(0, slash), &a);
    s.count = std::stoi(text.substr(slash + 1), &b);
    if (a != slash || b != text.size() - slash - 1) throw bad();
  } catch (const std::logic_error&) {
    throw bad();
  }
  if (s.count < 1 || s.index < 0 || s.index >= s.count) throw bad();
  return s;
}

}  // namespace jamfarm
