#pragma once
// `jamfarm slim`: a small copy of a catalog to commit or send, with every
// outcome, series, task, round and calibration it holds, and nothing that can
// be recomputed: the prepared packings of every task that is not stopped
// mid-run (their scenes: deterministic from their parameters; the rows and
// grain counts stay), the checkpoints of finished tasks, and of the time
// series all but those `jamfarm export` draws (or none, when asked), to 6
// significant digits and at most `series_points` samples each (what a figure
// shows: every k-th sample and the last). The copy resumes like the
// original (a task stopped mid-run keeps its packing and checkpoint; one not
// started prepares its packing again, to the same bytes) and exports the same
// phase diagram and figures: the outcomes are untouched. With
// drop_checkpoints the runs stopped mid-way lose their checkpoints (and
// packings) too: the copy is smaller, and resumed it runs them again from
// the start, to the same outcomes.
#include <cstdint>
#include <vector>
#include <string>

namespace jamfarm {

struct SlimReport {
  std::int64_t packings_dropped = 0, checkpoints_dropped = 0, series_dropped = 0, series_rounded = 0;
  std::int64_t series_decimated = 0;  // of the kept series, those cut to series_points
  std::int64_t bytes_before = 0, bytes_after = 0;
};

// Writes the copy to `target`, which must not exist. The source is only read
// (a consistent snapshot, even while a farm writes it).
// 400 samples draw a run's time course at 0.25 - 1 tau over 100 - 400 tau.
constexpr int kSlimSeriesPoints = 400;
SlimReport slim_copy(const std::string& source, const std::string& target, bool all_series = false,
                     int series_points = kSlimSeriesPoints, bool drop_checkpoints = false);

}  // namespace jamfarm
