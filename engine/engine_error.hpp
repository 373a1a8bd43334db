#pragma once
// The one error a running engine raises: a numerical blow-up or a runaway, with
// what, where and when, so that the run (not the farm) ends and says why.
#include <cstdint>
#include <stdexcept>
#include <string>

namespace jamfarm {

struct EngineError : std::runtime_error {
  enum class Kind {
    not_finite,     // NaN or inf in a position, velocity or force
    overlap,        // an overlap beyond the allowed fraction of D
    too_fast,       // a grain moves so far per step that dt no longer resolves a collision
    plate_runaway,  // the top plate decoupled and accelerated beyond what dt resolves
    escaped,        // a grain left the gap through a plate
  };
  Kind kind;
  std::int64_t step;
  double time;
  EngineError(Kind k, std::int64_t at_step, double at_time, const std::string& what)
      : std::runtime_error(what), kind(k), step(at_step), time(at_time) {}
};

// A run stopped on request (a signal to the farm) in a protocol that cannot
// checkpoint: it is abandoned and starts again on resume (runs are
// deterministic, so to the same outcome).
struct StopRequested : std::runtime_error {
  StopRequested() : std::runtime_error("stopped on request") {}
};

inline const char* to_string(EngineError::Kind k) {
  switch (k) {
    case EngineError::Kind::not_finite: return "not_finite";
    case EngineError::Kind::overlap: return "overlap";
    case EngineError::Kind::too_fast: return "too_fast";
    case EngineError::Kind::plate_runaway: return "plate_runaway";
    case EngineError::Kind::escaped: return "escaped";
  }
  return "?";
}

}  // namespace jamfarm
