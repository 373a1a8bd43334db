#include "scheduler/campaign_spec.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <tuple>

#include "scheduler/spec_reader.hpp"

namespace jamfarm {

namespace {

using nlohmann::json;
constexpr double kBig = 1e300;
constexpr double kLongestRun = 1e7;  // tau: 1e11 steps, years of a core
constexpr double kMostTasks = 1e6;   // a campaign larger than this is refused before anything is enumerated

// An axis: a number, a list, or {"from", "to", "step"} / {"from", "to", "count"}.
std::vector<double> read_axis(const SpecReader& r, const json& j, const std::string& path, double lo, double hi,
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

void read_stop(const SpecReader& r, const json& j, const std::string& p, StopRules& s) {
  s.t_max = r.number(j, p, "T_max", s.t_max, 0, kLongestRun, true);
  s.jam_velocity = r.number(j, p, "jam_velocity", s.jam_velocity, 0, kBig, true);
  s.jam_kinetic = r.number(j, p, "jam_kinetic", s.jam_kinetic, 0, kBig, true);
  s.jam_dwell = r.number(j, p, "jam_dwell", s.jam_dwell, 0, kBig, true);
  s.v_rel_error = r.number(j, p, "v_rel_error", s.v_rel_error, 0, 1, true);
  s.min_flow_time = r.number(j, p, "min_flow_time", s.min_flow_time, 0, kBig);
  s.watch_for_jam = r.boolean(j, p, "watch_for_jam", s.watch_for_jam);
}
json stop_json(const StopRules& s) {
  return {{"T_max", s.t_max}, {"jam_velocity", s.jam_velocity}, {"jam_kinetic", s.jam_kinetic},
          {"jam_dwell", s.jam_dwell}, {"v_rel_error", s.v_rel_error}, {"min_flow_time", s.min_flow_time},
          {"watch_for_jam", s.watch_for_jam}};
}
const std::set<std::string> kStopKeys{"T_max", "jam_velocity", "jam_kinetic", "jam_dwell", "v_rel_error",
                                      "min_flow_time", "watch_for_jam"};
std::set<std::string> with_stop(std::set<std::string> k) {
  k.insert(kStopKeys.begin(), kStopKeys.end());
  return k;
}

// Fields added after catalogs existed: a stored spec (a catalog's, a task's)
// that lacks one was written before it and means the old behaviour, which the
// canonical JSON leaves out, so old identities stay the same.
constexpr double kSolidThresholdOff = 2.0;  // no layer's solid fraction exceeds it

void read_creep(const SpecReader& r, const json& j, const std::string& p, CreepSpec& c, SpecOrigin origin) {
  r.only_keys(j, p, with_stop({"ramp_time", "sample_interval", "transient_fraction", "flow_min_strain", "unload_test",
                               "slip_tolerance", "unload_time", "order_threshold", "solid_threshold",
                               "order_check_interval", "series_points", "profile_slabs"}));
  c.ramp_time = r.number(j, p, "ramp_time", c.ramp_time, 0, kBig);
  c.sample_interval = r.number(j, p, "sample_interval", c.sample_interval, 0, kBig, true);
  c.transient_fraction = r.number(j, p, "transient_fraction", c.transient_fraction, 0, 0.9);
  c.flow_min_strain = r.number(j, p, "flow_min_strain", c.flow_min_strain, 0, kBig);
  c.unload_test = r.boolean(j, p, "unload_test", c.unload_test);
  c.slip_tolerance = r.number(j, p, "slip_tolerance", c.slip_tolerance, 0, kBig);
  c.unload_time = r.number(j, p, "unload_time", c.unload_time, 0, kBig, true);
  c.order_threshold = r.number(j, p, "order_threshold", c.order_threshold, 0, 1);
  c.solid_threshold = r.number(j, p, "solid_threshold", origin == SpecOrigin::stored ? kSolidThresholdOff : c.solid_threshold,
                               0, kSolidThresholdOff);
  c.order_check_interval = r.number(j, p, "order_check_interval", c.order_check_interval, 0, kBig, true);
  c.series_points = static_cast<int>(r.integer(j, p, "series_points", c.series_points, 16, 1000000));
  c.profile_slabs = static_cast<int>(r.integer(j, p, "profile_slabs", c.profile_slabs, 1, 10000));
  read_stop(r, j, p, c.stop);
}
json creep_json(const CreepSpec& c) {
  json j = stop_json(c.stop);
  j.update({{"ramp_time", c.ramp_time}, {"sample_interval", c.sample_interval},
            {"transient_fraction", c.transient_fraction}, {"flow_min_strain", c.flow_min_strain},
            {"unload_test", c.unload_test}, {"slip_tolerance", c.slip_tolerance}, {"unload_time", c.unload_time},
            {"order_threshold", c.order_threshold}, {"order_check_interval", c.order_check_interval},
            {"series_points", c.series_points}, {"profile_slabs", c.profile_slabs}});
  if (c.solid_threshold != kSolidThresholdOff) j["solid_threshold"] = c.solid_threshold;
  return j;
}

// Plates: {"kind": "random", "thickness", "source_phi"} or {"kind": "lattice",
// "spacing", "jitter_xy", "jitter_z"}; the flat plate_* keys of the first
// catalogs are the lattice's older spelling (and its canonical one, so that
// lattice specs keep their identities). No plates given: random.
void read_plates(const SpecReader& r, const json& prep, const std::string& pp, PlateSpec& s) {
  const bool flat = prep.contains("plate_spacing") || prep.contains("plate_jitter_xy") || prep.contains("plate_jitter_z");
  const json* pl = r.find(prep, "plates");
  if (flat && pl)
    r.fail(pp + ".plates", "give the plates either here or as the older plate_spacing / plate_jitter_* keys, not both");
  if (flat) {
    s.kind = PlateSpec::Kind::lattice;
    s.spacing = r.number(prep, pp, "plate_spacing", s.spacing, 0.5, 1.414, false);
    s.jitter_xy = r.number(prep, pp, "plate_jitter_xy", s.jitter_xy, 0, 0.5);
    s.jitter_z = r.number(prep, pp, "plate_jitter_z", s.jitter_z, 0, 0.5);
    return;
  }
  s.kind = PlateSpec::Kind::random;
  if (!pl) return;
  const std::string p = pp + ".plates";
  if (!pl->is_object()) r.fail(p, "expected an object such as {\"kind\": \"random\"}");
  s.kind = plate_kind_from_string(r.choice(*pl, p, "kind", "random", {"random", "lattice"}));
  if (s.kind == PlateSpec::Kind::random) {
    r.only_keys(*pl, p, {"kind", "thickness", "source_phi"});
    s.thickness = r.number(*pl, p, "thickness", s.thickness, 0.25, 3.0);
    s.source_phi = r.number(*pl, p, "source_phi", s.source_phi, 0.5, 0.66);
  } else {
    r.only_keys(*pl, p, {"kind", "spacing", "jitter_xy", "jitter_z"});
    s.spacing = r.number(*pl, p, "spacing", s.spacing, 0.5, 1.414, false);
    s.jitter_xy = r.number(*pl, p, "jitter_xy", s.jitter_xy, 0, 0.5);
    s.jitter_z = r.number(*pl, p, "jitter_z", s.jitter_z, 0, 0.5);
  }
  try {
    if (s.kind == PlateSpec::Kind::lattice && s.spacing + 2 * s.jitter_xy >= std::sqrt(2.0) * s.diameter)
      throw std::invalid_argument("spacing + 2 jitter_xy must be below sqrt(2) D, or grains fall through");
  } catch (const std::invalid_argument& e) {
    r.fail(p, e.what());
  }
}
void plates_json(const PlateSpec& s, json& prep) {
  if (s.kind == PlateSpec::Kind::lattice) {
    prep.update({{"plate_spacing", s.spacing}, {"plate_jitter_xy", s.jitter_xy}, {"plate_jitter_z", s.jitter_z}});
  } else {
    prep["plates"] = {{"kind", "random"}, {"thickness", s.thickness}, {"source_phi", s.source_phi}};
  }
}

// Sizes: {"kind": "mono"} (the default, left out of the canonical JSON),
// {"kind": "uniform", "width"} or {"kind": "bidisperse", "ratio", "fraction"}.
void read_sizes(const SpecReader& r, const json& prep, const std::string& pp, GrainSizes& g) {
  const json* sz = r.find(prep, "sizes");
  if (!sz) return;
  const std::string p = pp + ".sizes";
  if (!sz->is_object()) r.fail(p, "expected an object such as {\"kind\": \"uniform\", \"width\": 0.1}");
  g.kind = grain_sizes_kind_from_string(r.choice(*sz, p, "kind", "mono", {"mono", "uniform", "bidisperse"}));
  if (g.kind == GrainSizes::Kind::mono) {
    r.only_keys(*sz, p, {"kind"});
  } else if (g.kind == GrainSizes::Kind::uniform) {
    r.only_keys(*sz, p, {"kind", "width"});
    if (!sz->contains("width")) r.fail(p, "kind \"uniform\" needs \"width\" (diameters in [1 - width, 1 + width] D)");
    g.width = r.number(*sz, p, "width", g.width, 0, 0.5, true);
    if (g.width >= 0.5) r.fail(p + ".width", "must be below 0.5");
  } else {
    r.only_keys(*sz, p, {"kind", "ratio", "fraction"});
    g.ratio = r.number(*sz, p, "ratio", g.ratio, 1.0, 3.0);
    g.fraction = r.number(*sz, p, "fraction", g.fraction, 0, 1);
  }
}
json sizes_json(const GrainSizes& g) {
  if (g.kind == GrainSizes::Kind::uniform) return {{"kind", "uniform"}, {"width", g.width}};
  return {{"kind", "bidisperse"}, {"ratio", g.ratio}, {"fraction", g.fraction}};
}

}  // namespace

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

const char* to_string(CalibrationSpec::Criterion c) {
  return c == CalibrationSpec::Criterion::median ? "median" : "all_seeds";
}

CampaignSpec read_campaign(const std::string& path) {
  if (std::filesystem::is_directory(path)) throw SpecError(path + ": is a directory, not a campaign spec (a JSON file)");
  std::ifstream in(path);
  if (!in) throw SpecError(path + ": cannot open the campaign spec");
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
    throw SpecError(path + ": not valid JSON: " + e.what());
  }
  if (!duplicate.empty()) throw SpecError(path + ": the key \"" + duplicate + "\" appears twice in one object");
  return parse_campaign(j, path);
}

namespace {

// $.geometry: the box.
void read_geometry(const SpecReader& r, const json& j, CampaignSpec& c) {
  if (const json* g = r.find(j, "geometry")) {
    r.only_keys(*g, "$.geometry", {"lx", "ly", "lz"});
    c.geometry.lx = r.number(*g, "$.geometry", "lx", c.geometry.lx, 3.0, 1e4);
    c.geometry.ly = r.number(*g, "$.geometry", "ly", c.geometry.ly, 3.0, 1e4);
    c.geometry.lz = r.number(*g, "$.geometry", "lz", c.geometry.lz, 1.0, 1e4);
  }
}

// $.model: the contact law and the timestep.
void read_model(const SpecReader& r, const json& j, CampaignSpec& c) {
  if (const json* m = r.find(j, "model")) {
    r.only_keys(*m, "$.model", {"kn", "kt", "gamma_n", "gamma_t", "dt", "top_plate_mass"});
    c.model.kn = r.number(*m, "$.model", "kn", c.model.kn, 0, kBig, true);
    c.model.kt = r.number(*m, "$.model", "kt", 2.0 / 7.0 * c.model.kn, 0, kBig, true);
    c.model.gamma_n = r.number(*m, "$.model", "gamma_n", c.model.gamma_n, 0, kBig);
    c.model.gamma_t = r.number(*m, "$.model", "gamma_t", c.model.gamma_t, 0, kBig);
    c.model.dt = r.number(*m, "$.model", "dt", c.model.dt, 0, 1e-2, true);
    c.model.top_plate_mass = r.choice(*m, "$.model", "top_plate_mass", "plate", {"plate", "grain"}) == "plate"
                                 ? ModelParams::TopPlateMass::plate
                                 : ModelParams::TopPlateMass::grain;
  }
}

// $.preparation: how packings are made; random plates by default.
void read_preparation(const SpecReader& r, const json& j, CampaignSpec& c) {
  if (const json* p = r.find(j, "preparation")) {
    const std::string pp = "$.preparation";
    r.only_keys(*p, pp, {"variant", "initial_diameter", "inflation_time", "damping", "kinetic_threshold",
                         "max_relax_time", "max_final_overlap", "plates", "sizes", "plate_spacing", "plate_jitter_xy",
                         "plate_jitter_z"});
    auto& s = c.preparation;
    s.variant = preparation_variant_from_string(r.choice(*p, pp, "variant", "no-friction", {"no-friction", "friction"}));
    s.initial_diameter = r.number(*p, pp, "initial_diameter", s.initial_diameter, 0, 1, true);
    if (s.initial_diameter >= 1) r.fail(pp + ".initial_diameter", "must be below 1 (a fraction of the final diameter)");
    s.inflation_time = r.number(*p, pp, "inflation_time", s.inflation_time, 0, kBig, true);
    s.damping = r.number(*p, pp, "damping", s.damping, 0, kBig);
    s.kinetic_threshold = r.number(*p, pp, "kinetic_threshold", s.kinetic_threshold, 0, kBig, true);
    s.max_relax_time = r.number(*p, pp, "max_relax_time", s.max_relax_time, 0, kBig, true);
    s.max_final_overlap = r.number(*p, pp, "max_final_overlap", s.max_final_overlap, 0, 0.5, true);
    read_plates(r, *p, pp, s.plates);
    read_sizes(r, *p, pp, s.sizes);
  } else {
    c.preparation.plates.kind = PlateSpec::Kind::random;
  }
}

// $.phi_calibration: calibrated, fixed or nominal phi.
void read_phi_calibration(const SpecReader& r, const json& j, CampaignSpec& c, SpecOrigin origin) {
  if (const json* p = r.find(j, "phi_calibration")) {
    const std::string pp = "$.phi_calibration";
    r.only_keys(*p, pp, {"mode", "dV", "seeds", "phi_rcp", "pressure_threshold", "criterion"});
    const std::string mode = r.choice(*p, pp, "mode", "calibrate", {"calibrate", "fixed", "nominal"});
    c.phi_mode = mode == "calibrate" ? CampaignSpec::PhiMode::calibrate
                 : mode == "fixed"   ? CampaignSpec::PhiMode::fixed
                                     : CampaignSpec::PhiMode::nominal;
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
    c.calibration.phi_rcp = r.number(*p, pp, "phi_rcp", c.calibration.phi_rcp, 0.5, 0.74);
    c.calibration.pressure_threshold = r.number(*p, pp, "pressure_threshold", c.calibration.pressure_threshold, 0, 1, true);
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
void read_protocols(const SpecReader& r, const json& j, CampaignSpec& c, SpecOrigin origin) {
  if (!j.contains("protocols")) r.fail("$", "missing key \"protocols\" (one or more of creep, cycle, modulus)");
  {
    const json& p = j["protocols"];
    r.only_keys(p, "$.protocols", {"creep", "cycle", "modulus"});
    if (p.empty()) r.fail("$.protocols", "no protocol: give one or more of creep, cycle, modulus");
    if (const json* cr = r.find(p, "creep")) {
      c.creep = true;
      read_creep(r, *cr, "$.protocols.creep", c.creep_spec, origin);
    }
    if (const json* cy = r.find(p, "cycle")) {
      c.cycle = true;
      const std::string pp = "$.protocols.cycle";
      r.only_keys(*cy, pp, with_stop({"rate", "sample_interval", "relax_max", "curve_points"}));
      auto& s = c.cycle_spec;
      s.rate = r.number(*cy, pp, "rate", s.rate, 0, kBig, true);
      s.sample_interval = r.number(*cy, pp, "sample_interval", s.sample_interval, 0, kBig, true);
      s.relax_max = r.number(*cy, pp, "relax_max", s.relax_max, 0, kBig, true);
      s.curve_points = static_cast<int>(r.integer(*cy, pp, "curve_points", s.curve_points, 16, 1000000));
      read_stop(r, *cy, pp, s.stop);
    }
    if (const json* mo = r.find(p, "modulus")) {
      c.modulus = true;
      const std::string pp = "$.protocols.modulus";
      r.only_keys(*mo, pp, {"d_sigma_fraction", "n_theta", "settle_time", "average_time", "creep"});
      auto& s = c.modulus_spec;
      s.d_sigma_fraction = r.number(*mo, pp, "d_sigma_fraction", s.d_sigma_fraction, 0, 1e-3, true);
      s.n_theta = static_cast<int>(r.integer(*mo, pp, "n_theta", s.n_theta, 3, 3600));
      s.settle_time = r.number(*mo, pp, "settle_time", s.settle_time, 0, kBig, true);
      s.average_time = r.number(*mo, pp, "average_time", s.average_time, 0, kBig, true);
      s.creep = c.creep_spec;
      if (const json* cr = r.find(*mo, "creep")) read_creep(r, *cr, pp + ".creep", s.creep, origin);
    }
  }
}

// $.axes and $.combine: the grid, checked for duplicates and for its size.
void read_axes(const SpecReader& r, const json& j, CampaignSpec& c, const json* adaptive) {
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
    const bool needs_stress = c.creep || c.modulus;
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
                         (static_cast<int>(c.creep) + static_cast<int>(c.cycle) + static_cast<int>(c.modulus));
    if (tasks > kMostTasks) {
      std::ostringstream os;
      os << "the axes give " << tasks << " tasks (points x seeds x protocols), more than the " << kMostTasks
         << " one campaign may hold: split it into several campaigns, or use an adaptive section";
      r.fail("$.axes", os.str());
    }
  }
}

// $.adaptive: the lines to locate, and the first round's phi and seeds.
void read_adaptive_section(const SpecReader& r, const json& adaptive, CampaignSpec& c) {
  {
    c.adaptive = read_adaptive(r, adaptive, c.sigma, c.mu, c.creep_spec.stop.t_max);
    bool j1 = false, j2 = false, j3 = false;
    for (const auto& x : c.adaptive->targets) {
      j1 = j1 || x.wants(Line::J1);
      j2 = j2 || x.wants(Line::J2);
      j3 = j3 || x.wants(Line::J3);
    }
    if ((j1 || j2) && !c.creep) r.fail("$.protocols", "locating phi_J1 or phi_J2 needs the creep protocol");
    if (j1 && !c.creep_spec.stop.watch_for_jam)
      r.fail("$.protocols.creep.watch_for_jam", "locating phi_J1 needs creep runs that watch for a jam (true)");
    if (j3 && !c.cycle) r.fail("$.protocols", "locating phi_J3 needs the cycle protocol");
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
void read_engine(const SpecReader& r, const json& j, CampaignSpec& c) {
  if (const json* e = r.find(j, "engine")) {
    r.only_keys(*e, "$.engine", {"skin", "max_overlap", "max_step_displacement", "sort_every"});
    c.engine.skin = r.number(*e, "$.engine", "skin", c.engine.skin, 0, 2.0, true);
    c.engine.max_overlap = r.number(*e, "$.engine", "max_overlap", c.engine.max_overlap, 0, 1.0, true);
    c.engine.max_step_displacement =
        r.number(*e, "$.engine", "max_step_displacement", c.engine.max_step_displacement, 0, 1.0, true);
    c.engine.sort_every = static_cast<int>(r.integer(*e, "$.engine", "sort_every", c.engine.sort_every, 0, 1000000));
  }
}

// Every field with its value or default: the spec as stored, and its identity.
json canonical_json(const CampaignSpec& c) {
  // The canonical spec: every field with its value or default.
  const auto& m = c.model;
  const auto& p = c.preparation;
  json canon;
  canon["name"] = c.name;
  canon["geometry"] = {{"lx", c.geometry.lx}, {"ly", c.geometry.ly}, {"lz", c.geometry.lz}};
  canon["model"] = {{"kn", m.kn}, {"kt", m.kt}, {"gamma_n", m.gamma_n}, {"gamma_t", m.gamma_t}, {"dt", m.dt},
                    {"top_plate_mass", m.top_plate_mass == ModelParams::TopPlateMass::plate ? "plate" : "grain"}};
  canon["preparation"] = {{"variant", to_string(p.variant)}, {"initial_diameter", p.initial_diameter},
                          {"inflation_time", p.inflation_time}, {"damping", p.damping},
                          {"kinetic_threshold", p.kinetic_threshold}, {"max_relax_time", p.max_relax_time},
                          {"max_final_overlap", p.max_final_overlap}};
  plates_json(p.plates, canon["preparation"]);
  if (!p.sizes.monodisperse()) canon["preparation"]["sizes"] = sizes_json(p.sizes);
  json calib{{"mode", c.phi_mode == CampaignSpec::PhiMode::calibrate ? "calibrate"
                      : c.phi_mode == CampaignSpec::PhiMode::fixed   ? "fixed"
                                                                      : "nominal"}};
  if (c.phi_mode == CampaignSpec::PhiMode::fixed) calib["dV"] = c.dV;
  if (c.phi_mode == CampaignSpec::PhiMode::calibrate) {
    calib["seeds"] = c.calibration.seeds;
    calib["phi_rcp"] = c.calibration.phi_rcp;
    calib["pressure_threshold"] = c.calibration.pressure_threshold;
    if (c.calibration.criterion != CalibrationSpec::Criterion::all_seeds)
      calib["criterion"] = to_string(c.calibration.criterion);
  }
  canon["phi_calibration"] = calib;
  json protocols = json::object();
  if (c.creep) protocols["creep"] = creep_json(c.creep_spec);
  if (c.cycle) {
    json cy = stop_json(c.cycle_spec.stop);
    cy.update({{"rate", c.cycle_spec.rate}, {"sample_interval", c.cycle_spec.sample_interval},
               {"relax_max", c.cycle_spec.relax_max}, {"curve_points", c.cycle_spec.curve_points}});
    protocols["cycle"] = cy;
  }
  if (c.modulus)
    protocols["modulus"] = {{"d_sigma_fraction", c.modulus_spec.d_sigma_fraction}, {"n_theta", c.modulus_spec.n_theta},
                            {"settle_time", c.modulus_spec.settle_time}, {"average_time", c.modulus_spec.average_time},
                            {"creep", creep_json(c.modulus_spec.creep)}};
  canon["protocols"] = protocols;
  canon["axes"] = {{"phi", c.phi}, {"sigma", c.sigma}, {"mu", c.mu}, {"seeds", c.seeds}};
  canon["combine"] = c.zip ? "zip" : "product";
  canon["engine"] = {{"skin", c.engine.skin}, {"max_overlap", c.engine.max_overlap},
                     {"max_step_displacement", c.engine.max_step_displacement}, {"sort_every", c.engine.sort_every}};
  canon["checkpoint_minutes"] = c.checkpoint_minutes;
  if (c.adaptive) canon["adaptive"] = adaptive_json(*c.adaptive);
  return canon;
}

}  // namespace

CampaignSpec parse_campaign(const json& j, const std::string& file, SpecOrigin origin) {
  const SpecReader r(file);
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
