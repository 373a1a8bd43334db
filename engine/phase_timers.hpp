#pragma once
// Per-engine wall-clock timers of the step's phases (never static: two engines
// side by side keep their own).
#include <chrono>

namespace jamfarm {

struct PhaseTimers {
  double neighbor = 0, forces = 0, integrate = 0;  // seconds
  long rebuilds = 0;
  long prunes = 0;  // of the list scanned every step (engine.hpp: prune_skin)
  long steps = 0;
  double total() const { return neighbor + forces + integrate; }
};

class ScopedTimer {
 public:
  explicit ScopedTimer(double& acc) : acc_(acc), t0_(std::chrono::steady_clock::now()) {}
  ~ScopedTimer() { acc_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count(); }
  ScopedTimer(const ScopedTimer&) = delete;
  ScopedTimer& operator=(const ScopedTimer&) = delete;

 private:
  double& acc_;
  std::chrono::steady_clock::time_point t0_;
};

}  // namespace jamfarm
