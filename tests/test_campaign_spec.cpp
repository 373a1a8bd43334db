// Campaign specs are validated completely before anything runs; each error
// names the file, the JSON path and what was expected.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "scheduler/campaign_spec.hpp"
#include "engine/json_reader.hpp"
#include "scheduler/tasks.hpp"

namespace jamfarm {
namespace {

using nlohmann::json;

json valid() {
  return json::parse(R"({
    "name": "t", "geometry": {"lx": 6, "ly": 6, "lz": 4},
    "phi_calibration": {"mode": "nominal"},
    "protocols": {"creep": {"T_max": 5}, "cycle": {}},
    "axes": {"phi": [0.58, 0.6], "sigma": [2e-3], "mu": [0.1, 0.3], "seeds": 3}
  })");
}

std::string error_of(const json& j) {
  try {
    parse_campaign(j, "spec.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

void expect_error(const json& j, const std::string& fragment) {
  const std::string e = error_of(j);
  EXPECT_NE(e.find("spec.json: "), std::string::npos) << e;
  EXPECT_NE(e.find(fragment), std::string::npos) << "expected \"" << fragment << "\" in: " << e;
}

TEST(CampaignSpec, ValidSpecEnumeratesTheProductOfItsAxes) {
  const CampaignSpec s = parse_campaign(valid(), "spec.json");
  EXPECT_EQ(s.points().size(), 4u);
  EXPECT_EQ(s.seeds, (std::vector<long>{1, 2, 3}));
  const TaskPlan p = plan_tasks(s, 0.0);
  EXPECT_EQ(p.tasks.size(), 4u * 3 * 2);  // points x seeds x protocols
  EXPECT_EQ(p.packings.size(), 2u * 3);   // the no-friction packing is shared by every mu
  // Canonical: defaults filled in, so a spec that states a default is the same spec.
  json same = valid();
  same["protocols"]["creep"]["ramp_time"] = 0.5;
  EXPECT_EQ(parse_campaign(same, "x").canonical, s.canonical);
}

// Each section is one table of fields that drives the reading and the
// canonical JSON: every field given is read, and written back as given.
TEST(CampaignSpec, EveryFieldGivenIsWrittenBackAsGiven) {
  json j = valid();
  j["model"] = {{"kn", 1e5}, {"kt", 3e4}, {"gamma_n", 40}, {"gamma_t", 1}, {"dt", 5e-5}, {"top_plate_mass", "grain"}};
  j["preparation"] = {{"variant", "friction"}, {"initial_diameter", 0.4}, {"inflation_time", 3},
                      {"damping", 2}, {"kinetic_threshold", 1e-9}, {"max_relax_time", 50},
                      {"max_final_overlap", 0.04}, {"plates", {{"kind", "random"}, {"thickness", 1.5}, {"source_phi", 0.6}}},
                      {"sizes", {{"kind", "bidisperse"}, {"ratio", 1.4}, {"fraction", 0.3}}}};
  j["protocols"]["creep"] = {{"T_max", 7}, {"jam_velocity", 2e-3}, {"series_points", 99}, {"unload_test", false},
                             {"solid_threshold", 0.5}, {"watch_for_jam", true}};
  j["protocols"]["cycle"] = {{"rate", 3e-4}, {"curve_points", 77}, {"jam_dwell", 2}};
  j["protocols"]["modulus"] = {{"n_theta", 8}, {"settle_time", 3}, {"creep", {{"T_max", 9}}}};
  j["engine"] = {{"skin", 0.3}, {"sort_every", 5}};
  const json canon = parse_campaign(j, "spec.json").canonical;
  for (const char* section : {"model", "engine"})
    for (auto it = j[section].begin(); it != j[section].end(); ++it)
      EXPECT_EQ(canon[section][it.key()], it.value()) << section << "." << it.key();
  for (auto it = j["preparation"].begin(); it != j["preparation"].end(); ++it)
    EXPECT_EQ(canon["preparation"][it.key()], it.value()) << "preparation." << it.key();
  for (const char* protocol : {"creep", "cycle"})
    for (auto it = j["protocols"][protocol].begin(); it != j["protocols"][protocol].end(); ++it)
      EXPECT_EQ(canon["protocols"][protocol][it.key()], it.value()) << protocol << "." << it.key();
  EXPECT_EQ(canon["protocols"]["modulus"]["n_theta"], 8);
  EXPECT_EQ(canon["protocols"]["modulus"]["creep"]["T_max"], 9);
  EXPECT_TRUE(canon["protocols"]["creep"]["series_points"].is_number_integer());
  // And the canonical spec reads back to itself.
  EXPECT_EQ(parse_campaign(canon, "x").canonical, canon);
}

TEST(CampaignSpec, RangesWithStepOrCount) {
  json j = valid();
  j["axes"]["phi"] = {{"from", 0.58}, {"to", 0.62}, {"step", 0.01}};
  EXPECT_EQ(parse_campaign(j, "x").phi, (std::vector<double>{0.58, 0.59, 0.6, 0.61, 0.62}));
  j["axes"]["phi"] = {{"from", 0.6}, {"to", 0.64}, {"count", 3}};
  EXPECT_EQ(parse_campaign(j, "x").phi, (std::vector<double>{0.6, 0.62, 0.64}));
}

TEST(CampaignSpec, UnknownKeySuggestsTheNearest) {
  json j = valid();
  j["protocols"]["creep"]["T_mx"] = 3;
  expect_error(j, "$.protocols.creep.T_mx: unknown key; did you mean \"T_max\"?");
  json k = valid();
  k["axis"] = 1;
  expect_error(k, "$.axis: unknown key; did you mean \"axes\"?");
}

TEST(CampaignSpec, WrongType) {
  json j = valid();
  j["geometry"]["lx"] = "sixteen";
  expect_error(j, "$.geometry.lx: expected a number, got string");
  json k = valid();
  k["axes"]["seeds"] = 2.5;
  expect_error(k, "$.axes.seeds: expected a count of seeds or a list of integer seeds");
}

TEST(CampaignSpec, ValueOutOfRange) {
  json j = valid();
  j["axes"]["phi"] = {0.6, 0.9};
  expect_error(j, "$.axes.phi[1]: 0.9 is out of range");
  json k = valid();
  k["axes"]["mu"] = {-0.1};
  expect_error(k, "$.axes.mu[0]: -0.1 is out of range");
  json l = valid();
  l["axes"]["sigma"] = {0.0};  // creep needs a stress
  expect_error(l, "$.axes.sigma[0]: 0 is out of range");
}

TEST(CampaignSpec, EmptyAxis) {
  json j = valid();
  j["axes"]["sigma"] = json::array();
  expect_error(j, "$.axes.sigma: the axis is empty");
}

TEST(CampaignSpec, DuplicatePoints) {
  json j = valid();
  j["axes"]["phi"] = {0.6, 0.6};
  expect_error(j, "$.axes.phi: duplicate value 0.6");
  json z = valid();
  z["combine"] = "zip";
  z["axes"] = {{"phi", {0.6, 0.61}}, {"sigma", {2e-3, 2e-3}}, {"mu", {0.1, 0.1}}, {"seeds", 1}};
  EXPECT_EQ(parse_campaign(z, "x").points().size(), 2u);
  z["axes"]["phi"] = {0.6, 0.6};
  expect_error(z, "$.axes: duplicate point (phi 0.6, sigma 0.002, mu 0.1)");
  z["axes"] = {{"phi", {0.6, 0.61}}, {"sigma", {2e-3}}, {"mu", {0.1, 0.1}}, {"seeds", 1}};
  expect_error(z, "needs phi, sigma and mu of the same length");
}

TEST(CampaignSpec, MissingPieces) {
  json j = valid();
  j.erase("name");
  expect_error(j, "$.name: expected a non-empty string");
  json k = valid();
  k["axes"].erase("mu");
  expect_error(k, "$.axes: missing axis \"mu\"");
  json l = valid();
  l["protocols"] = json::object();
  expect_error(l, "$.protocols: no protocol");
  json m = valid();
  m["phi_calibration"] = {{"mode", "fixed"}};
  expect_error(m, "$.phi_calibration: mode \"fixed\" needs \"dV\"");
}

TEST(CampaignSpec, FileErrorsNameTheFile) {
  EXPECT_THROW(read_campaign("/nonexistent/spec.json"), InputError);
  try {
    read_campaign("/nonexistent/spec.json");
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/spec.json"), std::string::npos);
  }
}

TEST(CampaignSpec, TaskIdentityIsTheHashOfItsParameters) {
  const TaskPlan a = plan_tasks(parse_campaign(valid(), "a"), 0.0);
  json more = valid();
  more["axes"]["seeds"] = 4;
  more["name"] = "other name";  // the name is not part of a run's identity
  const TaskPlan b = plan_tasks(parse_campaign(more, "b"), 0.0);
  std::set<std::string> ha, hb;
  for (const auto& t : a.tasks) ha.insert(t.hash);
  for (const auto& t : b.tasks) hb.insert(t.hash);
  for (const auto& h : ha) EXPECT_TRUE(hb.count(h));  // extending adds tasks, keeps the old ones
  EXPECT_EQ(hb.size(), ha.size() + 4u * 2);
}

TEST(CampaignSpec, FilesThatAreNotSpecsAndSizesBeyondTheLimitsAreClearErrors) {
  const std::string dir = ::testing::TempDir() + "jamfarm_spec_dir";
  std::filesystem::create_directories(dir);
  auto message = [](const std::string& path) {
    try {
      read_campaign(path);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message(dir).find(dir + ": is a directory"), std::string::npos) << message(dir);
  const std::string dup = ::testing::TempDir() + "jamfarm_dup.json", big = ::testing::TempDir() + "jamfarm_big.json";
  std::ofstream(dup) << R"({"name": "a", "protocols": {"creep": {"T_max": 1, "T_max": 2}}, "axes": {}})";
  EXPECT_NE(message(dup).find(dup + ": the key \"T_max\" appears twice"), std::string::npos) << message(dup);
  std::ofstream(big) << R"({"name": "a", "protocols": {"creep": {}}, "axes": {"phi": [1e400]}})";
  EXPECT_NE(message(big).find(big + ": not valid JSON"), std::string::npos) << message(big);
  json j = valid();
  j["axes"]["phi"] = {{"from", 0.5}, {"to", 0.7}, {"count", 1000}};
  j["axes"]["sigma"] = {{"from", 1e-3}, {"to", 0.1}, {"count", 1000}};
  expect_error(j, "$.axes: the axes give");
  j = valid();
  j["protocols"]["creep"]["T_max"] = 1e300;
  expect_error(j, "$.protocols.creep.T_max");
  j = valid();
  j["preparation"]["initial_diameter"] = 1;
  expect_error(j, "$.preparation.initial_diameter: must be below 1");
}

TEST(CampaignSpec, PlatesAreRandomUnlessALatticeIsAskedFor) {
  const CampaignSpec plain = parse_campaign(valid(), "x");
  EXPECT_EQ(plain.preparation.plates.kind, PlateSpec::Kind::random);
  EXPECT_EQ(plain.canonical["preparation"]["plates"]["kind"], "random");
  json j = valid();
  j["preparation"]["plates"] = {{"kind", "lattice"}, {"spacing", 1.2}};
  const CampaignSpec lattice = parse_campaign(j, "x");
  EXPECT_EQ(lattice.preparation.plates.kind, PlateSpec::Kind::lattice);
  EXPECT_EQ(lattice.preparation.plates.spacing, 1.2);
  // The lattice's canonical spelling is the first catalogs' flat keys.
  EXPECT_FALSE(lattice.canonical["preparation"].contains("plates"));
  EXPECT_EQ(lattice.canonical["preparation"]["plate_spacing"], 1.2);
  json flat = valid();
  flat["preparation"] = {{"plate_spacing", 1.2}};
  EXPECT_EQ(parse_campaign(flat, "x").canonical, lattice.canonical);
  json both = flat;
  both["preparation"]["plates"] = {{"kind", "random"}};
  expect_error(both, "$.preparation.plates: give the plates either here or");
  json bad = valid();
  bad["preparation"]["plates"] = {{"kind", "bumpy"}};
  expect_error(bad, "$.preparation.plates.kind");
  bad["preparation"]["plates"] = {{"kind", "random"}, {"thickness", 9}};
  expect_error(bad, "$.preparation.plates.thickness");
  bad["preparation"]["plates"] = {{"kind", "random"}, {"spacing", 1.2}};
  expect_error(bad, "spacing");
}

TEST(CampaignSpec, SizeDispersityIsValidatedAndMonodisperseByDefault) {
  EXPECT_TRUE(parse_campaign(valid(), "x").preparation.sizes.monodisperse());
  EXPECT_FALSE(parse_campaign(valid(), "x").canonical["preparation"].contains("sizes"));
  json j = valid();
  j["preparation"]["sizes"] = {{"kind", "uniform"}, {"width", 0.1}};
  const CampaignSpec u = parse_campaign(j, "x");
  EXPECT_EQ(u.preparation.sizes.kind, GrainSizes::Kind::uniform);
  EXPECT_EQ(u.canonical["preparation"]["sizes"]["width"], 0.1);
  j["preparation"]["sizes"] = {{"kind", "uniform"}};
  expect_error(j, "$.preparation.sizes: kind \"uniform\" needs \"width\"");
  j["preparation"]["sizes"] = {{"kind", "uniform"}, {"width", 0.7}};
  expect_error(j, "$.preparation.sizes.width");
  j["preparation"]["sizes"] = {{"kind", "bidisperse"}, {"ratio", 5}};
  expect_error(j, "$.preparation.sizes.ratio");
  j["preparation"]["sizes"] = {{"kind", "bidisperse"}, {"width", 0.1}};
  expect_error(j, "width");
}

TEST(CampaignSpec, AStoredSpecMeansWhatTheJamfarmThatWroteItMeant) {
  json j = valid();
  j["phi_calibration"] = {{"mode", "calibrate"}};
  j["preparation"]["plates"] = {{"kind", "lattice"}};
  const CampaignSpec now = parse_campaign(j, "x");
  EXPECT_EQ(now.calibration.criterion, CalibrationSpec::Criterion::median);
  EXPECT_EQ(now.protocol_specs.creep.solid_threshold, 0.5);
  // A canonical spec of the first catalogs: no criterion, no solid_threshold.
  json old = now.canonical;
  old["phi_calibration"].erase("criterion");
  old["protocols"]["creep"].erase("solid_threshold");
  const CampaignSpec stored = parse_campaign(old, "catalog", SpecOrigin::stored);
  EXPECT_EQ(stored.calibration.criterion, CalibrationSpec::Criterion::all_seeds);
  EXPECT_GT(stored.protocol_specs.creep.solid_threshold, 1.0);  // layers not looked at
  EXPECT_EQ(stored.preparation.plates.kind, PlateSpec::Kind::lattice);
  EXPECT_EQ(stored.canonical, old);  // so its tasks keep their identities
  EXPECT_EQ(plan_tasks(stored, 0.0).tasks.front().hash, plan_tasks(parse_campaign(old, "catalog", SpecOrigin::stored), 0.0).tasks.front().hash);
  // And today's canonical spec reads back as itself.
  EXPECT_EQ(parse_campaign(now.canonical, "catalog", SpecOrigin::stored).canonical, now.canonical);
}

// A spec shipped in campaigns/ or bench/ that no longer parses would fail
// only when a user runs it; every one is read here as `jamfarm run` reads it.
TEST(CampaignSpec, EveryShippedSpecIsValid) {
  int specs = 0;
  for (const char* dir : {"campaigns", "bench"}) {
    for (const auto& entry : std::filesystem::directory_iterator(std::string(JAMFARM_SOURCE_DIR) + "/" + dir)) {
      if (entry.path().extension() != ".json") continue;
      ++specs;
      EXPECT_NO_THROW({
        const CampaignSpec spec = read_campaign(entry.path().string());
        EXPECT_FALSE(plan_tasks(spec, 0.0).tasks.empty()) << entry.path();
      }) << entry.path();
    }
  }
  EXPECT_GE(specs, 20);  // the folders were found
}

}  // namespace
}  // namespace jamfarm
