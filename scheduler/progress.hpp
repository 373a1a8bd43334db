#pragma once
// The farm's progress on stderr: in a terminal, one line rewritten as tasks
// end; in a log (Slurm, nohup, a file), a line every `log_interval` seconds
// and one at the end, so that a batch job says how far it got.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <string>

namespace jamfarm {

class Progress {
 public:
  // `what`: the stage ("tasks", "packings"); `total`: how many it has.
  Progress(std::string what, int total, bool on, double log_interval = 30.0)
      : what_(std::move(what)),
        total_(total),
        on_(on && total > 0),
        terminal_(isatty(STDERR_FILENO)),
        log_interval_(log_interval),
        t0_(clock::now()),
        last_(t0_) {
    if (on_ && !terminal_) std::fprintf(stderr, "jamfarm: %d %s to go\n", total_, what_.c_str());
  }
  // `running`: how many are in progress besides those ended (-1: not known).
  void update(int done, int failed, int running = -1) {
    if (!on_) return;
    done_ = done;
    failed_ = failed;
    running_ = running;
    const auto now = clock::now();
    if (terminal_) {
      print("\r", "   ");
    } else if (std::chrono::duration<double>(now - last_).count() >= log_interval_ || done + failed == total_) {
      print("", "\n");
      last_ = now;
      printed_final_ = done + failed == total_;
    }
  }
  ~Progress() {
    if (!on_) return;
    if (terminal_) std::fprintf(stderr, "\n");
    else if (!printed_final_) print("", "\n");
  }

 private:
  using clock = std::chrono::steady_clock;
  void print(const char* before, const char* after) const {
    const double min = std::chrono::duration<double>(clock::now() - t0_).count() / 60.0;
    const int ended = done_ + failed_;
    const double rate = min > 0 ? ended / min : 0;
    const double eta = rate > 0 ? (total_ - ended) / rate : 0;
    char running[32] = "";
    if (running_ >= 0) std::snprintf(running, sizeof running, ", %d running", running_);
    std::fprintf(stderr, "%sjamfarm: [%d/%d %s] %d failed%s, %.1f min, %.2f per min, ETA %.1f min%s", before, ended,
                 total_, what_.c_str(), failed_, running, min, rate, eta, after);
    std::fflush(stderr);
  }
  std::string what_;
  int total_;
  bool on_, terminal_;
  double log_interval_;
  clock::time_point t0_, last_;
  int done_ = 0, failed_ = 0, running_ = -1;
  bool printed_final_ = false;
};

}  // namespace jamfarm
