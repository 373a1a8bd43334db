#pragma once
// The per-user cache of what jamfarm measured on this machine (a set-up's phi
// calibration for run-one, the engine's rate for plan): $XDG_CACHE_HOME/jamfarm,
// else ~/.cache/jamfarm; empty when neither is set (then nothing is cached).
#include <cstdlib>
#include <filesystem>

namespace jamfarm::app {

inline std::filesystem::path user_cache_dir() {
  const char* xdg = std::getenv("XDG_CACHE_HOME");
  const char* home = std::getenv("HOME");
  if (xdg && *xdg) return std::filesystem::path(xdg) / "jamfarm";
  if (home && *home) return std::filesystem::path(home) / ".cache" / "jamfarm";
  return {};
}

// Where `jamfarm bench` leaves the rate it measured (JSON: particle_steps_per_s,
// host, when, code_version), for `jamfarm plan`'s cost.
inline std::filesystem::path engine_rate_file() {
  const auto dir = user_cache_dir();
  return dir.empty() ? dir : dir / "engine-rate.json";
}

}  // namespace jamfarm::app
