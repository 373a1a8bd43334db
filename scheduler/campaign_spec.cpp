#include "scheduler/campaign_spec.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <tuple>

#include "engine/json_reader.hpp"
#include "engine/json_fields.hpp"
#include "engine/model_fields.hpp"

namespace jamfarm {

namespace {

using nlohmann::json;
constexpr double kBig = 1e300;
constexpr double kLongestRun = 1e7;  // tau: 1e11 steps, years of a core
constexpr double kMostTasks = 1e6;   // a campaign larger than this is refused before anything is enumerated

// An axis: a number, a list, or {"from", "to", "step"} / {"from", "to", "count"}.
std::vector<double> read_axis(const JsonReader& r, const json& j, const std::string& path, double lo, double hi,
                              bool lo_open, bool zip) {
  std::vector<double> v;
  if (j.is_number()) {
    v.push_back(r.number(j, path, lo, hi, lo_open));
  } else if (j.is_array()) {
    for (std::size_t k = 0; k < j.size(); ++k) v.push_back(r.number(j[k], path + "[" + std::to_string(k) + "]", lo, hi, lo_open));
  } else if (j.is_object()) {
    r.only_keys(j, path, {"from", "to", "step", "count"});
    if (!j.contains("from") || !j.contains("to")) r.fail(path, "a range needs \"from\" and \"to\"");
    const double a = r.number(j["from"], path + ".from", lo, hi, lo_open);
    const double b = r.number(j["to"], path + ".to", lo, hi, lo_open);
    if (b < a) r.fail(path, "\"to\" must not be below \"from\"");
    if (j.contains("step") == j.contains("count")) r.fail(path, "a range needs exactly one of \"step\" or \"count\"");
    if (j.contains("step")) {
      const double s = r.number(j["step"], path + ".step", 0, kBig, true);
      const auto n = static_cast<long>(std::floor((b - a) / s + 1e-9));
      if (n > 100000) r.fail(path + ".step", "gives more than 100000 values");
      for (long k = 0; k <= n; ++k) v.push_back(a + static_cast<double>(k) * s);
    } else {
      const long n = r.integer(j["count"], path + ".count", 1, 100000);
      for (long k = 0; k < n; ++k) v.push_back(n == 1 ? a : a + (b - a) * static_cast<double>(k) / static_cast<double>(n - 1));
    }
    // Round to 12 digits: 0.6 + 2 * 0.01 is 0.62, not 0.6200000000000001.
    for (double& x : v) x = std::stod(std::to_string(std::round(x * 1e12) / 1e12));
  } else {
    r.fail(path, "expected a number, a list of numbers, or {\"from\", \"to\", \"step\" or \"count\"}");
  }
  if (v.empty()) r.fail(path, "the axis is empty");
  if (zip) return v;  // zipped axes repeat values; their points are checked instead
  std::vector<double> sorted = v;
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t k = 1; k < sorted.size(); ++k)
    if (sorted[k] == sorted[k - 1]) r.fail(path, "duplicate value " + json(sorted[k]).dump());
  return v;
}

// The fields of each section (docs/campaign-spec.md): key, member, range.
const JsonFields<StopRules> kStopFields{
    {"T_max", &StopRules::t_max, 0, kLongestRun, true},
    {"jam_velocity", &StopRules::jam_velocity, 0, kBig, true},
    {"jam_kinetic", &StopRules::jam_kinetic, 0, kBig, true},
    {"jam_dwell", &StopRules::jam_dwell, 0, kBig, true},
    {"v_rel_error", &StopRules::v_rel_error, 0, 1, true},
    {"min_flow_time", &StopRules::min_flow_time, 0, kBig},
    {"watch_for_jam", &StopRules::watch_for_jam},
};
const JsonFields<CreepSpec> kCreepFields{
    {"ramp_time", &CreepSpec::ramp_time, 0, kBig},
    {"sample_interval", &CreepSpec::sample_interval, 0, kBig, true},
    {"transient_fraction", &CreepSpec::transient_fraction, 0, 0.9},
    {"flow_min_strain", &CreepSpec::flow_min_strain, 0, kBig},
    {"unload_test", &CreepSpec::unload_test},
    {"slip_tolerance", &CreepSpec::slip_tolerance, 0, kBig},
    {"unload_time", &CreepSpec::unload_time, 0, kBig, true},
    {"order_threshold", &CreepSpec::order_threshold, 0, 1},
    {"order_check_interval", &CreepSpec::order_check_interval, 0, kBig, true},
    {"series_points", &CreepSpec::series_points, 16, 1000000},
    {"profile_slabs", &CreepSpec::profile_slabs, 1, 10000},
};
const JsonFields<CycleSpec> kCycleFields{
    {"rate", &CycleSpec::rate, 0, kBig, true},
    {"sample_interval", &CycleSpec::sample_interval, 0, kBig, true},
    {"relax_max", &CycleSpec::relax_max, 0, kBig, true},
    {"curve_points", &CycleSpec::curve_points, 16, 1000000},
};
const JsonFields<ModulusSpec> kModulusFields{
    {"d_sigma_fraction", &ModulusSpec::d_sigma_fraction, 0, 1e-3, true},
    {"n_theta", &ModulusSpec::n_theta, 3, 3600},
    {"settle_time", &ModulusSpec::settle_time, 0, kBig, true},
    {"average_time", &ModulusSpec::average_time, 0, kBig, true},
};
const JsonFields<Box> kGeometryFields{
    {"lx", &Box::lx, 3.0, 1e4},
    {"ly", &Box::ly, 3.0, 1e4},
    {"lz", &Box::lz, 1.0, 1e4},
};
const JsonFields<PreparationSpec> kPreparationFields{
    {"initial_diameter", &PreparationSpec::initial_diameter, 0, 1, true},
    {"inflation_time", &PreparationSpec::inflation_time, 0, kBig, true},
    {"damping", &PreparationSpec::damping, 0, kBig},
    {"kinetic_threshold", &PreparationSpec::kinetic_threshold, 0, kBig, true},
    {"max_relax_time", &PreparationSpec::max_relax_time, 0, kBig, true},
    {"max_final_overlap", &PreparationSpec::max_final_overlap, 0, 0.5, true},
};
const JsonFields<PlateSpec> kRandomPlateFields{
    {"thickness", &PlateSpec::thickness, 0.25, 3.0},
    {"source_phi", &PlateSpec::source_phi, 0.5, 0.66},
};
const JsonFields<PlateSpec> kLatticePlateFields{
    {"spacing", &PlateSpec::spacing, 0.5, 1.414},
    {"jitter_xy", &PlateSpec::jitter_xy, 0, 0.5},
    {"jitter_z", &PlateSpec::jitter_z, 0, 0.5},
};
// The lattice's older spelling, flat in $.preparation (and its canonical one).
JsonFields<PlateSpec> flat_lattice_fields() {
  JsonFields<PlateSpec> t = kLatticePlateFields;
  for (auto& f : t) f.key = "plate_" + f.key;
  return t;
}
const JsonFields<PlateSpec> kFlatLatticePlateFields = flat_lattice_fields();
const JsonFields<GrainSizes> kUniformSizeFields{{"width", &GrainSizes::width, 0, 0.5, true}};
const JsonFields<GrainSizes> kBidisperseSizeFields{
    {"ratio", &GrainSizes::ratio, 1.0, 3.0},
    {"fraction", &GrainSizes::fraction, 0, 1},
};
const JsonFields<CalibrationSpec> kCalibrationFields{
    {"phi_rcp", &CalibrationSpec::phi_rcp, 0.5, 0.74},
    {"pressure_threshold", &CalibrationSpec::pressure_threshold, 0, 1, true},
};
const JsonFields<EngineOptions> kEngineFields{
    {"skin", &EngineOptions::skin, 0, 2.0, true},
    {"max_overlap", &EngineOptions::max_overlap, 0, 1.0, true},
    {"max_step_displacement", &EngineOptions::max_step_displacement, 0, 1.0, true},
    {"sort_every", &EngineOptions::sort_every, 0, 1000000},
};

// A section of fields plus the stop rules (creep, cycle): one object in the spec.
template <class S>
void read_with_stop(const JsonReader& r, const json& j, const std::string& p, const JsonFields<S>& table,
                    std::set<std::string> extra, S& s) {
  r.only_keys(j, p, field_keys(kStopFields, field_keys(table, std::move(extra))));
  read_fields(r, j, p, table, s);
  read_fields(r, j, p, kStopFields, s.stop);
}
template <class S>
json with_stop_json(const JsonFields<S>& table, const S& s) {
  json j = json::object();
  write_fields(kStopFields, s.stop, j);
  write_fields(table, s, j);
  return j;
}

// Fields added after catalogs existed: a stored spec (a catalog's, a task's)
// that lacks one was written before it and means the old behaviour, which the
// canonical JSON leaves out, so old identities stay the same.
constexpr double kSolidThresholdOff = 2.0;  // no layer's solid fraction exceeds it

void read_creep(const JsonReader& r, const json& j, const std::string& p, CreepSpec& c, SpecOrigin origin) {
  read_with_stop(r, j, p, kCreepFields, {"solid_threshold"}, c);
  c.solid_threshold = r.number(j, p, "solid_threshold", origin == SpecOrigin::stored ? kSolidThresholdOff : c.solid_threshold,
                               0, kSolidThresholdOff);
}
json creep_json(const CreepSpec& c) {
  json j = with_stop_json(kCreepFields, c);
  if (c.solid_threshold != kSolidThresholdOff) j["solid_threshold"] = c.solid_threshold;
  return j;
}

// Plates: {"kind": "random", "thickness", "source_phi"} or {"kind": "lattice",
// "spacing", "jitter_xy", "jitter_z"}; the flat plate_* keys of the first
// catalogs are the lattice's older spelling (and its canonical one, so that
// lattice specs keep their identities). No plates given: random.
void read_plates(const JsonReader& r, const json& prep, const std::string& pp, PlateSpec& s) {
  const bool flat = prep.contains("plate_spacing") || prep.contains("plate_jitter_xy") || prep.contains("plate_jitter_z");
  const json* pl = r.find(prep, "plates");
  if (flat && pl)
    r.fail(pp + ".plates", "give the plates either here or as the older plate_spacing / plate_jitter_* keys, not both");
  if (flat) {
    s.kind = PlateSpec::Kind::lattice;
    read_fields(r, prep, pp, kFlatLatticePlateFields, s);
    return;
  }
  s.kind = PlateSpec::Kind::random;
  if (!pl) return;
  const std::string p = pp + ".plates";
  if (!pl->is_object()) r.fail(p, "expected an object such as {\"kind\": \"random\"}");
  s.kind = plate_kind_from_string(r.choice(*pl, p, "kind", "random", {"random", "lattice"}));
  const auto& table = s.kind == PlateSpec::Kind::random ? kRandomPlateFields : kLatticePlateFields;
  r.only_keys(*pl, p, field_keys(table, {"kind"}));
  read_fields(r, *pl, p, table, s);
  try {
    if (s.kind == PlateSpec::Kind::lattice && s.spacing + 2 * s.jitter_xy >= std::sqrt(2.0) * s.diameter)
      throw std::invalid_argument("spacing + 2 jitter_xy must be below sqrt(2) D, or grains fall through");
  } catch (const std::invalid_argument& e) {
    r.fail(p, e.what());
  }
}
void plates_json(const PlateSpec& s, json& prep) {
  if (s.kind == PlateSpec::Kind::lattice) {
    write_fields(kFlatLatticePlateFields, s, prep);
  } else {
    prep["plates"] = {{"kind", "random"}};
    write_fields(kRandomPlateFields, s, prep["plates"]);
  }
}

// Sizes: {"kind": "mono"} (the default, left out of the canonical JSON),
// {"kind": "uniform", "width"} or {"kind": "bidisperse", "ratio", "fraction"}.
void read_sizes(const JsonReader& r, const json& prep, const std::string& pp, GrainSizes& g) {
  const json* sz = r.find(prep, "sizes");
  if (!sz) return;
  const std::string p = pp + ".sizes";
  if (!sz->is_object()) r.fail(p, "expected an object such as {\"kind\": \"uniform\", \"width\": 0.1}");
  g.kind = grain_sizes_kind_from_string(r.choice(*sz, p, "kind", "mono", {"mono", "uniform", "bidisperse"}));
  if (g.kind == GrainSizes::Kind::mono) {
    r.only_keys(*sz, p, {"kind"});
  } else if (g.kind == GrainSizes::Kind::uniform) {
    r.only_keys(*sz, p, field_keys(kUniformSizeFields, {"kind"}));
    if (!sz->contains("width")) r.fail(p, "kind \"uniform\" needs \"width\" (diameters in [1 - width, 1 + width] D)");
    read_fields(r, *sz, p, kUniformSizeFields, g);
    if (g.width >= 0.5) r.fail(p + ".width", "must be below 0.5");
  } else {
    r.only_keys(*sz, p, field_keys(kBidisperseSizeFields, {"kind"}));
    read_fields(r, *sz, p, kBidisperseSizeFields, g);
  }
}
json sizes_json(const GrainSizes& g) {
  json j{{"kind", to_string(g.kind)}};
  write_fields(g.kind == GrainSizes::Kind::uniform ? kUniformSizeFields : kBidisperseSizeFields, g, j);
  return j;
}

}  // namespace

bool CampaignSpec::runs(Protocol p) const { return std::find(protocols.begin(), protocols.end(), p) != protocols.end(); }

std::vector<CampaignSpec::Point> CampaignSpec::points() const {
  std::vector<Point> out;
  if (zip) {
    for (std::size_t k = 0; k < phi.size(); ++k) out.push_back({phi[k], sigma[k], mu[k]});
  } else {
    for (double m : mu)
      for (double s : sigma)
        for (double p : phi) out.push_back({p, s, m});
  }
  return out;
}

const char* to_string(CampaignSpec::PhiMode m) {
  return m == CampaignSpec::PhiMode::calibrate ? "calibrate" : m == CampaignSpec::PhiMode::fixed ? "fixed" : "nominal";
}

CampaignSpec::PhiMode phi_mode_from_string(const std::string& s) {
  for (auto m : {CampaignSpec::PhiMode::calibrate, CampaignSpec::PhiMode::fixed, CampaignSpec::PhiMode::nominal})
    if (s == to_string(m)) return m;
  throw std::invalid_argument("phi_calibration.mode: expected calibrate, fixed or nominal, got \"" + s + "\"");
}

const char* to_string(CalibrationSpec::Criterion c) {
  return c == CalibrationSpec::Criterion::median ? "median" : "all_seeds";
}

CampaignSpec read_campaign(const std::string& path) {
  if (std::filesystem::is_directory(path)) throw InputError(path + ": is a directory, not a campaign spec (a JSON file)");
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open the campaign spec");
  // A key given twice in one object is an error (JSON keeps one silently).
  std::vector<std::set<std::string>> keys;
  std::string duplicate;
  const json::parser_callback_t check = [&](int, json::parse_event_t event, json& parsed) {
    if (event == json::parse_event_t::object_start) keys.emplace_back();
    if (event == json::parse_event_t::object_end && !keys.empty()) keys.pop_back();
    if (event == json::parse_event_t::key && !keys.empty() && !keys.back().insert(parsed.get<std::string>()).second &&
        duplicate.empty())
      duplicate = parsed.get<std::string>();
    return true;
  };
  json j;
  try {
    j = json::parse(in, check);
  } catch (const json::exception& e) {  // syntax, and numbers out of range (1e400)
    throw InputError(path + ": not valid JSON: " + e.what());
  }
  if (!duplicate.empty()) throw InputError(path + ": the key \"" + duplicate + "\" appears twice in one object");
  return parse_campaign(j, path);
}

namespace {

// $.geometry: the box.
void read_geometry(const JsonReader& r, const json& j, CampaignSpec& c) {
  if (const json* g = r.find(j, "geometry")) {
    r.only_keys(*g, "$.geometry", field_keys(kGeometryFields));
    read_fields(r, *g, "$.geometry", kGeometryFields, c.geometry);
  }
}

// $.model: the contact law and the timestep.
void read_model(const JsonReader& r, const json& j, CampaignSpec& c) {
  if (const json* m = r.find(j, "model")) {
    r.only_keys(*m, "$.model", field_keys(model_fields(), {"top_plate_mass"}));
    read_fields(r, *m, "$.model", model_fields(), c.model);
    c.model.top_plate_mass =
        top_plate_mass_from_string(r.choice(*m, "$.model", "top_plate_mass", "plate", {"plate", "grain"}));
  }
}

// $.preparation: how packings are made; random plates by default.
void read_preparation(const JsonReader& r, const json& j, CampaignSpec& c) {
  if (const json* p = r.find(j, "preparation")) {
    const std::string pp = "$.preparation";
    r.only_keys(*p, pp, field_keys(kPreparationFields, field_keys(kFlatLatticePlateFields, {"variant", "plates", "sizes"})));
    auto& s = c.preparation;
    s.variant = preparation_variant_from_string(r.choice(*p, pp, "variant", "no-friction", {"no-friction", "friction"}));
    read_fields(r, *p, pp, kPreparationFields, s);
    if (s.initial_diameter >= 1) r.fail(pp + ".initial_diameter", "must be below 1 (a fraction of the final diameter)");
    read_plates(r, *p, pp, s.plates);
    read_sizes(r, *p, pp, s.sizes);
  } else {
    c.preparation.plates.kind = PlateSpec::Kind::random;
  }
}

// $.phi_calibration: calibrated, fixed or nominal phi.
void read_phi_calibration(const JsonReader& r, const json& j, CampaignSpec& c, SpecOrigin origin) {
  if (const json* p = r.find(j, "phi_calibration")) {
    const std::string pp = "$.phi_calibration";
    r.only_keys(*p, pp, field_keys(kCalibrationFields, {"mode", "dV", "seeds", "criterion"}));
    c.phi_mode = phi_mode_from_string(r.choice(*p, pp, "mode", "calibrate", {"calibrate", "fixed", "nominal"}));
    if (c.phi_mode == CampaignSpec::PhiMode::fixed) {
      if (!p->contains("dV")) r.fail(pp, "mode \"fixed\" needs \"dV\" (D^3)");
      c.dV = r.number((*p)["dV"], pp + ".dV", -c.geometry.volume(), c.geometry.volume());
    } else if (p->contains("dV")) {
      r.fail(pp + ".dV", "only with mode \"fixed\"");
    }
    if (const json* s = r.find(*p, "seeds")) {
      if (!s->is_array() || s->empty()) r.fail(pp + ".seeds", "expected a non-empty list of integer seeds");
      c.calibration.seeds.clear();
      for (std::size_t k = 0; k < s->size(); ++k)
        c.calibration.seeds.push_back(static_cast<std::uint64_t>(r.integer((*s)[k], pp + ".seeds[" + std::to_string(k) + "]", 0, 1L << 40)));
    }
    read_fields(r, *p, pp, kCalibrationFields, c.calibration);
    // A stored spec without it predates the choice: every seed had to be unjammed.
    const std::string fallback = origin == SpecOrigin::stored ? "all_seeds" : "median";
    c.calibration.criterion = r.choice(*p, pp, "criterion", fallback, {"median", "all_seeds"}) == "median"
                                  ? CalibrationSpec::Criterion::median
                                  : CalibrationSpec::Criterion::all_seeds;
  } else {
    c.calibration.criterion = origin == SpecOrigin::stored ? CalibrationSpec::Criterion::all_seeds
                                                           : CalibrationSpec::Criterion::median;
  }
}

// $.protocols: creep, cycle, modulus.
void read_protocols(const JsonReader& r, const json& j, CampaignSpec& c, SpecOrigin origin) {
  if (!j.contains("protocols")) r.fail("$", "missing key \"protocols\" (one or more of " + protocol_names() + ")");
  {
    const json& p = j["protocols"];
    std::set<std::string> names;
    for (Protocol k : kProtocols) names.insert(to_string(k));
    r.only_keys(p, "$.protocols", names);
    if (p.empty()) r.fail("$.protocols", "no protocol: give one or more of " + protocol_names());
    ProtocolSpecs& s = c.protocol_specs;
    for (Protocol k : kProtocols) {
      const json* section = r.find(p, to_string(k));
      if (!section) continue;
      c.protocols.push_back(k);
      const std::string pp = std::string("$.protocols.") + to_string(k);
      switch (k) {
        case Protocol::creep: read_creep(r, *section, pp, s.creep, origin); break;
        case Protocol::cycle: read_with_stop(r, *section, pp, kCycleFields, {}, s.cycle); break;
        case Protocol::modulus:
          r.only_keys(*section, pp, field_keys(kModulusFields, {"creep"}));
          read_fields(r, *section, pp, kModulusFields, s.modulus);
          s.modulus.creep = s.creep;  // the campaign's creep, read before
          if (const json* cr = r.find(*section, "creep")) read_creep(r, *cr, pp + ".creep", s.modulus.creep, origin);
          break;
      }
    }
  }
}

// $.axes and $.combine: the grid, checked for duplicates and for its size.
void read_axes(const JsonReader& r, const json& j, CampaignSpec& c, const json* adaptive) {
  if (!j.contains("axes")) r.fail("$", "missing key \"axes\" (phi, sigma, mu, seeds)");
  {
    const json& a = j["axes"];
    r.only_keys(a, "$.axes", {"phi", "sigma", "mu", "seeds"});
    for (const char* k : {"phi", "sigma", "mu", "seeds"}) {
      // An adaptive campaign chooses its own phi and seeds after the first round.
      const bool optional = adaptive && (std::string(k) == "phi" || std::string(k) == "seeds");
      if (!a.contains(k) && !optional) r.fail("$.axes", std::string("missing axis \"") + k + "\"");
    }
    c.zip = r.choice(j, "$", "combine", "product", {"product", "zip"}) == "zip";
    if (adaptive && c.zip) r.fail("$.combine", "an adaptive campaign combines its axes as a product");
    if (a.contains("phi")) c.phi = read_axis(r, a["phi"], "$.axes.phi", 0, 0.7405, true, c.zip);
    const bool needs_stress = c.runs(Protocol::creep) || c.runs(Protocol::modulus);
    c.sigma = read_axis(r, a["sigma"], "$.axes.sigma", 0, 1.0, needs_stress, c.zip);
    c.mu = read_axis(r, a["mu"], "$.axes.mu", 0, 10.0, false, c.zip);
    const json& s = a.contains("seeds") ? a["seeds"] : json(0);
    if (!a.contains("seeds")) {
      // filled in from the adaptive section below
    } else if (s.is_number_integer()) {
      const long n = r.integer(s, "$.axes.seeds", 1, 100000);
      for (long k = 1; k <= n; ++k) c.seeds.push_back(k);
    } else if (s.is_array()) {
      if (s.empty()) r.fail("$.axes.seeds", "the axis is empty");
      std::set<long> seen;
      for (std::size_t k = 0; k < s.size(); ++k) {
        const long v = r.integer(s[k], "$.axes.seeds[" + std::to_string(k) + "]", 0, 1L << 40);
        if (!seen.insert(v).second) r.fail("$.axes.seeds", "duplicate seed " + std::to_string(v));
        c.seeds.push_back(v);
      }
    } else {
      r.fail("$.axes.seeds", "expected a count of seeds or a list of integer seeds");
    }
  }
  if (c.zip) {
    if (c.phi.size() != c.sigma.size() || c.phi.size() != c.mu.size())
      r.fail("$.axes", "\"combine\": \"zip\" needs phi, sigma and mu of the same length (" +
                           std::to_string(c.phi.size()) + ", " + std::to_string(c.sigma.size()) + ", " +
                           std::to_string(c.mu.size()) + ")");
    std::set<std::tuple<double, double, double>> seen;
    for (const auto& p : c.points())
      if (!seen.insert({p.phi, p.sigma, p.mu}).second)
        r.fail("$.axes", "duplicate point (phi " + json(p.phi).dump() + ", sigma " + json(p.sigma).dump() + ", mu " +
                             json(p.mu).dump() + ")");
  }
  {
    // The size of the grid, counted before anything is enumerated.
    const double points = c.zip ? static_cast<double>(c.phi.size())
                                : static_cast<double>(c.phi.size()) * static_cast<double>(c.sigma.size()) *
                                      static_cast<double>(c.mu.size());
    const double tasks = points * static_cast<double>(std::max<std::size_t>(c.seeds.size(), 1)) *
                         static_cast<double>(c.protocols.size());
    if (tasks > kMostTasks) {
      std::ostringstream os;
      os << "the axes give " << tasks << " tasks (points x seeds x protocols), more than the " << kMostTasks
         << " one campaign may hold: split it into several campaigns, or use an adaptive section";
      r.fail("$.axes", os.str());
    }
  }
}

// $.adaptive: the lines to locate, and the first round's phi and seeds.
void read_adaptive_section(const JsonReader& r, const json& adaptive, CampaignSpec& c) {
  {
    c.adaptive = read_adaptive(r, adaptive, c.sigma, c.mu, c.protocol_specs.creep.stop.t_max);
    bool j1 = false, j2 = false, j3 = false;
    for (const auto& x : c.adaptive->targets) {
      j1 = j1 || x.wants(Line::J1);
      j2 = j2 || x.wants(Line::J2);
      j3 = j3 || x.wants(Line::J3);
    }
    if ((j1 || j2) && !c.runs(Protocol::creep)) r.fail("$.protocols", "locating phi_J1 or phi_J2 needs the creep protocol");
    if (j1 && !c.protocol_specs.creep.stop.watch_for_jam)
      r.fail("$.protocols.creep.watch_for_jam", "locating phi_J1 needs creep runs that watch for a jam (true)");
    if (j3 && !c.runs(Protocol::cycle)) r.fail("$.protocols", "locating phi_J3 needs the cycle protocol");
    // The first round: the axes' phi and seeds if given, else the section's.
    if (c.phi.empty()) c.phi = initial_phi(*c.adaptive);
    for (double x : c.phi) {
      if (x < c.adaptive->phi_min || x > c.adaptive->phi_max)
        r.fail("$.axes.phi", json(x).dump() + " is outside the adaptive range $.adaptive.phi");
      if (on_phi_grid(x) != x)
        r.fail("$.axes.phi", json(x).dump() + " is not on the adaptive phi grid (multiples of 1e-4)");
    }
    if (c.seeds.empty())
      for (long k = 1; k <= c.adaptive->seeds_min; ++k) c.seeds.push_back(k);
  }
}

// $.engine: the engine's options.
void read_engine(const JsonReader& r, const json& j, CampaignSpec& c) {
  if (const json* e = r.find(j, "engine")) {
    r.only_keys(*e, "$.engine", field_keys(kEngineFields));
    read_fields(r, *e, "$.engine", kEngineFields, c.engine);
  }
}

// Every field with its value or default: the spec as stored, and its identity.
json canonical_json(const CampaignSpec& c) {
  json canon;
  canon["name"] = c.name;
  write_fields(kGeometryFields, c.geometry, canon["geometry"]);
  write_fields(model_fields(), c.model, canon["model"]);
  canon["model"]["top_plate_mass"] = to_string(c.model.top_plate_mass);
  json& prep = canon["preparation"];
  prep["variant"] = to_string(c.preparation.variant);
  write_fields(kPreparationFields, c.preparation, prep);
  plates_json(c.preparation.plates, prep);
  if (!c.preparation.sizes.monodisperse()) prep["sizes"] = sizes_json(c.preparation.sizes);
  json calib{{"mode", to_string(c.phi_mode)}};
  if (c.phi_mode == CampaignSpec::PhiMode::fixed) calib["dV"] = c.dV;
  if (c.phi_mode == CampaignSpec::PhiMode::calibrate) {
    calib["seeds"] = c.calibration.seeds;
    write_fields(kCalibrationFields, c.calibration, calib);
    if (c.calibration.criterion != CalibrationSpec::Criterion::all_seeds)
      calib["criterion"] = to_string(c.calibration.criterion);
  }
  canon["phi_calibration"] = calib;
  json protocols = json::object();
  const ProtocolSpecs& s = c.protocol_specs;
  for (Protocol k : c.protocols) {
    json& out = protocols[to_string(k)];
    switch (k) {
      case Protocol::creep: out = creep_json(s.creep); break;
      case Protocol::cycle: out = with_stop_json(kCycleFields, s.cycle); break;
      case Protocol::modulus:
        write_fields(kModulusFields, s.modulus, out);
        out["creep"] = creep_json(s.modulus.creep);
        break;
    }
  }
  canon["protocols"] = protocols;
  canon["axes"] = {{"phi", c.phi}, {"sigma", c.sigma}, {"mu", c.mu}, {"seeds", c.seeds}};
  canon["combine"] = c.zip ? "zip" : "product";
  write_fields(kEngineFields, c.engine, canon["engine"]);
  canon["checkpoint_minutes"] = c.checkpoint_minutes;
  if (c.adaptive) canon["adaptive"] = adaptive_json(*c.adaptive);
  return canon;
}

}  // namespace

CampaignSpec parse_campaign(const json& j, const std::string& file, SpecOrigin origin) {
  const JsonReader r(file);
  CampaignSpec c;
  c.file = file;
  r.only_keys(j, "$", {"name", "description", "geometry", "model", "preparation", "phi_calibration", "protocols",
                       "axes", "combine", "engine", "checkpoint_minutes", "adaptive"});
  const json* adaptive = r.find(j, "adaptive");
  if (!j.contains("name") || !j["name"].is_string() || j["name"].get<std::string>().empty())
    r.fail("$.name", "expected a non-empty string naming the campaign");
  c.name = j["name"];

  read_geometry(r, j, c);
  read_model(r, j, c);
  read_preparation(r, j, c);
  read_phi_calibration(r, j, c, origin);
  read_protocols(r, j, c, origin);
  read_axes(r, j, c, adaptive);
  if (adaptive) read_adaptive_section(r, *adaptive, c);
  read_engine(r, j, c);
  c.checkpoint_minutes = r.number(j, "$", "checkpoint_minutes", c.checkpoint_minutes, 0, kBig, true);

  c.canonical = canonical_json(c);
  return c;
}

}  // namespace jamfarm
