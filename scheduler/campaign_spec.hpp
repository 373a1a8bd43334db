#pragma once
// A campaign: which (phi, sigma, mu) points and seeds to run, with which
// protocols, in which geometry. Read from JSON and validated completely before
// anything runs (docs/campaign-spec.md lists every field).
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "engine/engine.hpp"
#include "engine/preparation.hpp"
#include "protocols/phi_calibration.hpp"
#include "protocols/protocol.hpp"
#include "scheduler/adaptive_spec.hpp"

namespace jamfarm {

struct CampaignSpec {
  std::string name;
  Box geometry{16, 16, 8, false};
  ModelParams model;  // mu comes from the mu axis
  PreparationSpec preparation;
  enum class PhiMode { calibrate, fixed, nominal } phi_mode = PhiMode::calibrate;
  double dV = 0;  // fixed mode
  CalibrationSpec calibration;
  std::vector<Protocol> protocols;  // those the campaign runs, in kProtocols' order
  ProtocolSpecs protocol_specs;     // every protocol's spec (defaults for those not run)
  std::vector<double> phi, sigma, mu;
  std::vector<long> seeds;
  bool zip = false;  // combine the axes element by element instead of the full product
  // Adaptive campaigns: the axes' phi and seeds are the first round (filled
  // in from the section when absent); later rounds are proposed (adaptive.hpp).
  std::optional<AdaptiveSpec> adaptive;
  EngineOptions engine;
  double checkpoint_minutes = 5;  // wall time between checkpoints of a long run
  nlohmann::json canonical;       // the whole spec with every default filled in
  std::string file;

  struct Point {
    double phi, sigma, mu;
  };
  std::vector<Point> points() const;
  bool runs(Protocol p) const;
};

// Where a spec comes from decides what a missing field means: in a user's
// file, today's default; in a stored spec (a catalog's, a task's parameters),
// the behaviour of the jamfarm that wrote it, for the fields added since
// (docs/campaign-spec.md, "Fields added later").
enum class SpecOrigin { file, stored };

// Throws InputError (file: JSON path: what was expected).
CampaignSpec read_campaign(const std::string& path);
CampaignSpec parse_campaign(const nlohmann::json& j, const std::string& file, SpecOrigin origin = SpecOrigin::file);
const char* to_string(CalibrationSpec::Criterion c);
const char* to_string(CampaignSpec::PhiMode m);  // "calibrate", "fixed", "nominal"
CampaignSpec::PhiMode phi_mode_from_string(const std::string& s);

}  // namespace jamfarm
