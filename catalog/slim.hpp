#pragma once
// `jamfarm slim`: a small copy of a catalog to commit or send, with every
// outcome, series, task, round and calibration it holds, and nothing that can
// be recomputed: the prepared packings of finished tasks (their scenes:
// deterministic from their parameters; the rows and grain counts stay) and the checkpoints of finished tasks; of the time series,
// those `jamfarm export` draws (or all, when asked), to 6 significant digits
// (what a figure shows). The copy resumes like the original (unfinished tasks
// keep their packings and checkpoints) and exports the same phase diagram and
// figures: the outcomes are untouched.
#include <cstdint>
#include <vector>
#include <string>

namespace jamfarm {

struct SlimReport {
  std::int64_t packings_dropped = 0, checkpoints_dropped = 0, series_dropped = 0, series_rounded = 0;
  std::int64_t bytes_before = 0, bytes_after = 0;
};

// Writes the copy to `target`, which must not exist. The source is only read
// (a consistent snapshot, even while a farm writes it).
SlimReport slim_copy(const std::string& source, const std::string& target, bool all_series = false);

}  // namespace jamfarm
