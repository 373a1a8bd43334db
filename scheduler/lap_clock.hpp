#pragma once
// A task's wall time, handed to the catalog in pieces: at each checkpoint,
// then at its end (Catalog::store_checkpoint, finish, fail), so that a run
// stopped and resumed counts every segment its checkpoints keep. Each lap()
// is the seconds since the previous one (or since the clock was made).
#include <chrono>

namespace jamfarm {

class LapClock {
 public:
  double lap() {
    const auto now = std::chrono::steady_clock::now();
    const double seconds = std::chrono::duration<double>(now - last_).count();
    last_ = now;
    return seconds;
  }

 private:
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

}  // namespace jamfarm
