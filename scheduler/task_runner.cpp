#include "scheduler/task_runner.hpp"

#include <sstream>

#include "engine/scene_io.hpp"
#include "protocols/outcome_json.hpp"
#include "protocols/protocol.hpp"
#include "scheduler/campaign_spec.hpp"
#include "scheduler/tasks.hpp"

namespace jamfarm {

using nlohmann::json;

namespace {

json series_json(const RunOutcome& o) {
  json j = series_to_json(o.series);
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
  const CreepCheckpoints checkpoints{input.checkpoint, save_checkpoint, s.checkpoint_minutes};
  const std::optional<RunOutcome> out =
      run_protocol(protocol_from_string(task.protocol), scene, task.sigma, s.protocol_specs, s.engine, stop, &checkpoints);
  TaskResult result;
  if (!out) {
    result.interrupted = true;  // a creep run saved a checkpoint; the others start again on resume
    return result;
  }
  result.series = series_json(*out);
  result.outcome = outcome_to_json(*out);
  return result;
}

}  // namespace jamfarm
