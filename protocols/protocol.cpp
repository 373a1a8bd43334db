#include "protocols/protocol.hpp"

#include <chrono>
#include <cmath>
#include <cstring>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "protocols/creep.hpp"
#include "protocols/shear_modulus.hpp"
#include "protocols/stress_cycle.hpp"

namespace jamfarm {

const char* to_string(Protocol p) {
  switch (p) {
    case Protocol::creep: return "creep";
    case Protocol::cycle: return "cycle";
    case Protocol::modulus: return "modulus";
  }
  return "?";
}

std::string protocol_names() {
  std::string names;
  for (Protocol p : kProtocols) names += std::string(names.empty() ? "" : ", ") + to_string(p);
  return names;
}

Protocol protocol_from_string(std::string_view name) {
  for (Protocol p : kProtocols)
    if (name == to_string(p)) return p;
  throw std::invalid_argument("unknown protocol \"" + std::string(name) + "\" (expected one of " + protocol_names() + ")");
}

double longest_run(Protocol p, const ProtocolSpecs& s, double sigma) {
  switch (p) {
    case Protocol::creep: return s.creep.stop.t_max;
    case Protocol::cycle: return 2 * sigma / s.cycle.rate + s.cycle.relax_max;  // up, down, rest
    case Protocol::modulus:
      return s.modulus.creep.stop.t_max + 2 * (s.modulus.n_theta + 1) * (s.modulus.settle_time + s.modulus.average_time);
  }
  return 0;
}

namespace {

constexpr char kCheckpointMagic[8] = {'J', 'F', 'T', 'A', 'S', 'K', '0', '1'};

// A creep run in chunks of 1 tau: between them a checkpoint, or a stop.
std::optional<RunOutcome> checkpointed_creep(const Scene& packing, const CreepSpec& spec, const EngineOptions& options,
                                             const std::atomic<bool>* stop, const CreepCheckpoints& cp) {
  std::unique_ptr<Engine> engine;
  std::istringstream saved(cp.resume_from.value_or(std::string()));
  bool resumed = false;
  if (cp.resume_from) {
    char magic[8];
    saved.read(magic, 8);
    if (!saved || std::memcmp(magic, kCheckpointMagic, 8) != 0) throw std::runtime_error("corrupt checkpoint");
    try {
      engine = std::make_unique<Engine>(Engine::load_checkpoint(saved));
      resumed = true;
    } catch (const CheckpointVersionError&) {
      // Saved by another jamfarm: start again from the packing. Runs are
      // deterministic, so the outcome is the one the run would have had.
    }
  }
  if (!resumed) {
    engine = std::make_unique<Engine>(packing, options);
    engine->set_mu(packing.model.mu);
  }
  CreepRun run(*engine, spec);
  if (resumed) run.load(saved);
  auto last = std::chrono::steady_clock::now();
  const auto every = std::chrono::duration<double>(60.0 * cp.every_minutes);
  auto save = [&] {
    std::ostringstream os;
    os.write(kCheckpointMagic, 8);
    engine->save_checkpoint(os);
    run.save(os);
    cp.save(os.str(), run.time());
  };
  const auto chunk = std::max<std::int64_t>(1, std::llround(1.0 / spec.sample_interval));
  while (!run.advance(chunk)) {
    if (stop && stop->load()) {
      save();
      return std::nullopt;
    }
    if (std::chrono::steady_clock::now() - last > every) {
      save();
      last = std::chrono::steady_clock::now();
    }
  }
  return run.finish();
}

}  // namespace

std::optional<RunOutcome> run_protocol(Protocol p, const Scene& packing, double sigma, const ProtocolSpecs& specs,
                                       const EngineOptions& options, const std::atomic<bool>* stop,
                                       const CreepCheckpoints* checkpoints) {
  try {
    switch (p) {
      case Protocol::creep: {
        CreepSpec spec = specs.creep;
        spec.sigma = sigma;
        if (checkpoints) return checkpointed_creep(packing, spec, options, stop, *checkpoints);
        Engine e(packing, options);
        e.set_stop_flag(stop);
        return run_creep(e, spec);
      }
      case Protocol::cycle: {
        CycleSpec spec = specs.cycle;
        spec.sigma = sigma;
        return run_stress_cycle(packing, spec, options, stop);
      }
      case Protocol::modulus: {
        ModulusSpec spec = specs.modulus;
        spec.creep.sigma = sigma;
        return run_shear_modulus(packing, spec, options, stop);
      }
    }
  } catch (const StopRequested&) {
    return std::nullopt;  // no checkpoint: the run starts again on resume
  }
  throw std::invalid_argument("run_protocol: no such protocol");
}

}  // namespace jamfarm
