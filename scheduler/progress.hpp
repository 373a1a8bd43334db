#pragma once
// The farm's progress line on stderr (only when it is a terminal).
#include <unistd.h>

#include <chrono>
#include <cstdio>

namespace jamfarm {

class Progress {
 public:
  Progress(int total, bool on) : total_(total), on_(on && isatty(STDERR_FILENO)), t0_(clock::now()) {}
  void update(int done, int failed) {
    if (!on_) return;
    const double min = std::chrono::duration<double>(clock::now() - t0_).count() / 60.0;
    const double rate = min > 0 ? (done + failed) / min : 0;
    const double eta = rate > 0 ? (total_ - done - failed) / rate : 0;
    std::fprintf(stderr, "\r[%d/%d] failed %d, %.1f tasks/min, ETA %.1f min   ", done + failed, total_, failed, rate,
                 eta);
    std::fflush(stderr);
  }
  ~Progress() {
    if (on_) std::fprintf(stderr, "\n");
  }

 private:
  using clock = std::chrono::steady_clock;
  int total_;
  bool on_;
  clock::time_point t0_;
};


}  // namespace jamfarm
