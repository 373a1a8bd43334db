#include "scheduler/task_runner.hpp"

#include <chrono>
#include <cmath>
#include <cstring>
#include <memory>
#include <sstream>

#include "engine/scene_io.hpp"
#include "protocols/creep.hpp"
#include "protocols/outcome_json.hpp"
#include "protocols/shear_modulus.hpp"
#include "protocols/stress_cycle.hpp"
#include "scheduler/campaign_spec.hpp"
#include "scheduler/tasks.hpp"

namespace jamfarm {

using nlohmann::json;

namespace {

constexpr char kCheckpointMagic[8] = {'J', 'F', 'T', 'A', 'S', 'K', '0', '1'};

json series_json(const RunOutcome& o) {
  json rows = json::array();
  for (const Sample& x : o.series) rows.push_back({x.t, x.sigma, x.x, x.v, x.K_t, x.K_r, x.U_n, x.U_t, x.Z, x.P, x.sliding});
  json j{{"columns", {"t", "sigma", "x", "v", "K_t", "K_r", "U_n", "U_t", "Z", "P", "sliding"}}, {"rows", rows}};
  if (!o.cycle_curve.empty()) {
    json c = json::array();
    for (const auto& [s, x] : o.cycle_curve) c.push_back({s, x});
    j["cycle_curve"] = c;
  }
  return j;
}

}  // namespace

PackingResult prepare_packing(const json& p, const EngineOptions& options, const std::atomic<bool>* stop) {
  const PreparedPacking pk = prepare_from_params(p, options, stop);
  std::ostringstream os;
  write_scene_json(pk.scene, os);
  return {os.str(),
          {{"grains", pk.scene.grains.size()},
           {"phi", pk.scene.grain_volume() / (pk.scene.box.volume() - p["dV"].get<double>())},
           {"phi_nominal", pk.scene.nominal_phi()},
           {"pressure", pk.pressure},
           {"Z", pk.contact_number},
           {"steps", pk.steps}}};
}

TaskResult run_task(const TaskInput& input, const CheckpointSink& save_checkpoint, const std::atomic<bool>* stop) {
  const TaskRecord& task = input.task;
  const CampaignSpec s = parse_campaign(json::parse(task.params), "task " + std::to_string(task.id), SpecOrigin::stored);
  std::istringstream in(input.packing);
  Scene scene = read_scene_json(in, "packing " + task.packing_hash);
  scene.model.mu = task.mu;
  TaskResult result;
  RunOutcome out;
  if (task.protocol == "creep") {
    CreepSpec spec = s.creep_spec;
    spec.sigma = task.sigma;
    std::unique_ptr<Engine> engine;
    std::istringstream cin_(input.checkpoint.value_or(std::string()));
    bool resumed = false;
    if (input.checkpoint) {
      char magic[8];
      cin_.read(magic, 8);
      if (!cin_ || std::memcmp(magic, kCheckpointMagic, 8) != 0) throw std::runtime_error("corrupt checkpoint");
      try {
        engine = std::make_unique<Engine>(Engine::load_checkpoint(cin_));
        resumed = true;
      } catch (const CheckpointVersionError&) {
        // Saved by another jamfarm: start again from the packing. Runs are
        // deterministic, so the outcome is the one the run would have had.
      }
    }
    if (!resumed) {
      engine = std::make_unique<Engine>(scene, s.engine);
      engine->set_mu(task.mu);
    }
    CreepRun run(*engine, spec);
    if (resumed) run.load(cin_);
    auto last = std::chrono::steady_clock::now();
    const auto every = std::chrono::duration<double>(60.0 * s.checkpoint_minutes);
    auto save = [&] {
      std::ostringstream os;
      os.write(kCheckpointMagic, 8);
      engine->save_checkpoint(os);
      run.save(os);
      save_checkpoint(os.str(), run.time());
    };
    // Chunks of 1 tau: between them a checkpoint, or a stop on request.
    const auto chunk = std::max<std::int64_t>(1, std::llround(1.0 / spec.sample_interval));
    while (!run.advance(chunk)) {
      if (stop && stop->load()) {
        save();
        result.interrupted = true;
        return result;
      }
      if (std::chrono::steady_clock::now() - last > every) {
        save();
        last = std::chrono::steady_clock::now();
      }
    }
    out = run.finish();
  } else if (task.protocol == "cycle") {
    CycleSpec spec = s.cycle_spec;
    spec.sigma = task.sigma;
    try {
      out = run_stress_cycle(scene, spec, s.engine, stop);
    } catch (const StopRequested&) {
      result.interrupted = true;  // no checkpoint: the cycle starts again on resume
      return result;
    }
  } else if (task.protocol == "modulus") {
    ModulusSpec spec = s.modulus_spec;
    spec.creep.sigma = task.sigma;
    try {
      out = run_shear_modulus(scene, spec, s.engine, stop);
    } catch (const StopRequested&) {
      result.interrupted = true;  // no checkpoint: the sweep starts again on resume
      return result;
    }
  } else {
    throw std::runtime_error("unknown protocol \"" + task.protocol + "\" (expected creep, cycle or modulus)");
  }
  result.series = series_json(out);
  result.outcome = outcome_to_json(out);
  return result;
}

}  // namespace jamfarm
