#include "engine/scene_io.hpp"

#include "engine/json_reader.hpp"
#include "engine/model_fields.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <set>
#include <sstream>
#include <stdexcept>

namespace jamfarm {

using nlohmann::json;

namespace {

json vec(const Vec3& a) { return json::array({a.x(), a.y(), a.z()}); }
json vec2(const Vec2& a) { return json::array({a.x(), a.y()}); }
json vecs(const std::vector<Vec3>& a) {
  json out = json::array();
  for (const auto& p : a) out.push_back(vec(p));
  return out;
}

// Ranges are checked by validate(), on the whole scene.
double any_number(const JsonReader& r, const json& obj, const std::string& path, const char* key, double fallback) {
  return r.number(obj, path, key, fallback, -JsonReader::kAny, JsonReader::kAny);
}

Plate read_plate(const JsonReader& r, const json& j, const std::string& path, bool moving) {
  std::set<std::string> keys{"x", "diameter", "mass"};
  if (moving) keys.insert({"displacement", "velocity"});
  r.only_keys(j, path, keys);
  Plate p;
  p.x = r.vec3s(r.at(j, path, "x"), path + ".x");
  p.diameter = j.contains("diameter") ? r.numbers(j["diameter"], path + ".diameter", p.size())
                                      : std::vector<double>(p.size(), 1.0);
  p.mass = j.contains("mass") ? r.numbers(j["mass"], path + ".mass", p.size()) : std::vector<double>(p.size(), 1.0);
  if (j.contains("displacement")) p.displacement = r.vec2(j["displacement"], path + ".displacement");
  if (j.contains("velocity")) p.velocity = r.vec2(j["velocity"], path + ".velocity");
  return p;
}

json plate_json(const Plate& p, bool moving) {
  json j{{"x", vecs(p.x)}, {"diameter", p.diameter}, {"mass", p.mass}};
  if (moving) {
    j["displacement"] = vec2(p.displacement);
    j["velocity"] = vec2(p.velocity);
  }
  return j;
}

}  // namespace

void write_scene_json(const Scene& s, std::ostream& out) {
  json j;
  j["format"] = "jamfarm-scene";
  j["version"] = 1;
  j["box"] = {{"lx", s.box.lx}, {"ly", s.box.ly}, {"lz", s.box.lz}, {"periodic_z", s.box.periodic_z}};
  const auto& m = s.model;
  write_fields(model_fields(), m, j["model"]);
  j["model"]["mu"] = m.mu;
  j["model"]["top_plate_mass"] = to_string(m.top_plate_mass);
  j["time"] = s.time;
  j["step"] = s.step;
  j["grains"] = {{"x", vecs(s.grains.x)},
                 {"v", vecs(s.grains.v)},
                 {"omega", vecs(s.grains.omega)},
                 {"diameter", s.grains.diameter},
                 {"mass", s.grains.mass}};
  j["bottom_plate"] = plate_json(s.bottom, false);
  j["top_plate"] = plate_json(s.top, true);
  json c = json::array();
  for (const auto& h : s.history) c.push_back({h.i, h.j, h.u_t.x(), h.u_t.y(), h.u_t.z()});
  j["contacts"] = c;
  out << j.dump() << '\n';
}

void write_scene_json(const Scene& s, const std::string& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot open for writing");
  write_scene_json(s, out);
  if (!out) throw std::runtime_error(path + ": write failed");
}

Scene read_scene_json(std::istream& in, const std::string& name) {
  json j;
  try {
    j = json::parse(in);
  } catch (const json::parse_error& e) {
    throw std::invalid_argument(name + ": not valid JSON (" + e.what() + ")");
  }
  const JsonReader r(name);
  r.only_keys(j, "$", {"format", "version", "box", "model", "time", "step", "grains", "bottom_plate", "top_plate",
                       "contacts"});
  if (!j.contains("format") || j["format"] != "jamfarm-scene") r.fail("$.format", "expected \"jamfarm-scene\"");
  if (!j.contains("version") || j["version"] != 1) r.fail("$.version", "expected 1 (this jamfarm reads version 1)");
  Scene s;
  const json& b = r.at(j, "$", "box");
  r.only_keys(b, "$.box", {"lx", "ly", "lz", "periodic_z"});
  s.box.lx = r.number(r.at(b, "$.box", "lx"), "$.box.lx");
  s.box.ly = r.number(r.at(b, "$.box", "ly"), "$.box.ly");
  s.box.lz = r.number(r.at(b, "$.box", "lz"), "$.box.lz");
  s.box.periodic_z = r.boolean(b, "$.box", "periodic_z", s.box.periodic_z);
  if (j.contains("model")) {
    const json& m = j["model"];
    r.only_keys(m, "$.model", field_keys(model_fields(), {"mu", "top_plate_mass"}));
    read_fields(r, m, "$.model", model_fields(), s.model);
    s.model.mu = any_number(r, m, "$.model", "mu", s.model.mu);
    s.model.top_plate_mass = top_plate_mass_from_string(
        r.choice(m, "$.model", "top_plate_mass", to_string(s.model.top_plate_mass), {"plate", "grain"}));
  }
  s.time = any_number(r, j, "$", "time", 0.0);
  if (j.contains("step")) {
    if (!j["step"].is_number_integer()) r.fail("$.step", "expected an integer");
    s.step = j["step"].get<std::int64_t>();
  }
  const json& g = r.at(j, "$", "grains");
  r.only_keys(g, "$.grains", {"x", "v", "omega", "diameter", "mass"});
  s.grains.x = r.vec3s(r.at(g, "$.grains", "x"), "$.grains.x");
  const std::size_t n = s.grains.size();
  s.grains.v = g.contains("v") ? r.vec3s(g["v"], "$.grains.v") : std::vector<Vec3>(n, Vec3::Zero());
  s.grains.omega = g.contains("omega") ? r.vec3s(g["omega"], "$.grains.omega") : std::vector<Vec3>(n, Vec3::Zero());
  if (s.grains.v.size() != n) r.fail("$.grains.v", "expected " + std::to_string(n) + " velocities");
  if (s.grains.omega.size() != n) r.fail("$.grains.omega", "expected " + std::to_string(n) + " angular velocities");
  s.grains.diameter =
      g.contains("diameter") ? r.numbers(g["diameter"], "$.grains.diameter", n) : std::vector<double>(n, 1.0);
  s.grains.mass = g.contains("mass") ? r.numbers(g["mass"], "$.grains.mass", n) : std::vector<double>(n, 1.0);
  if (j.contains("bottom_plate")) s.bottom = read_plate(r, j["bottom_plate"], "$.bottom_plate", false);
  if (j.contains("top_plate")) s.top = read_plate(r, j["top_plate"], "$.top_plate", true);
  if (j.contains("contacts")) {
    const json& c = j["contacts"];
    if (!c.is_array()) r.fail("$.contacts", "expected an array of [i, j, ux, uy, uz]");
    for (std::size_t k = 0; k < c.size(); ++k) {
      const std::string p = "$.contacts[" + std::to_string(k) + "]";
      if (!c[k].is_array() || c[k].size() != 5 || !c[k][0].is_number_unsigned() || !c[k][1].is_number_unsigned())
        r.fail(p, "expected [i, j, ux, uy, uz] with integer i, j");
      s.history.push_back({c[k][0].get<std::uint32_t>(), c[k][1].get<std::uint32_t>(),
                           Vec3(r.number(c[k][2], p), r.number(c[k][3], p), r.number(c[k][4], p))});
    }
  }
  try {
    validate(s);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(name + ": " + e.what());
  }
  return s;
}

Scene read_scene_json(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument(path + ": cannot open scene file");
  return read_scene_json(in, path);
}

namespace {

[[noreturn]] void data_error(const std::string& name, int line, const std::string& what) {
  throw std::invalid_argument(name + ":" + std::to_string(line) + ": " + what);
}

struct LammpsAtom {
  int type;
  double d, rho;
  Vec3 x, v = Vec3::Zero(), w = Vec3::Zero();
};
struct LammpsData {
  std::map<long, LammpsAtom> atoms;
  double xlo = 0, xhi = 0, ylo = 0, yhi = 0;
  int lines = 0;
};

// The atoms (Atoms # sphere, Velocities) and the box in x and y of a data
// file, with errors naming the line.
LammpsData parse_lammps_data(std::istream& in, const std::string& name) {
  int lineno = 0;
  auto fail = [&](int line, const std::string& what) { data_error(name, line, what); };
  // Whole-token numbers, or an error naming the line.
  auto real = [&](const std::string& t) {
    std::size_t used = 0;
    double v = 0;
    try {
      v = std::stod(t, &used);
    } catch (const std::exception&) {
    }
    if (used != t.size()) fail(lineno, "\"" + t + "\" is not a number");
    return v;
  };
  auto whole = [&](const std::string& t) {
    const double v = real(t);
    if (v != std::floor(v)) fail(lineno, "\"" + t + "\" is not an integer");
    return static_cast<long>(v);
  };
  LammpsData data;
  auto& atoms = data.atoms;
  double &xlo = data.xlo, &xhi = data.xhi, &ylo = data.ylo, &yhi = data.yhi;
  bool have_x = false, have_y = false;
  long natoms = -1;
  std::string line, section;
  while (std::getline(in, line)) {
    ++lineno;
    if (lineno == 1) continue;  // the title line
    const auto hash = line.find('#');
    std::string body = line.substr(0, hash);
    std::istringstream ls(body);
    std::vector<std::string> tok;
    for (std::string t; ls >> t;) tok.push_back(t);
    if (tok.empty()) continue;
    if (std::isalpha(static_cast<unsigned char>(tok[0][0]))) {
      section = tok[0];
      if (section == "Atoms" && hash != std::string::npos && line.find("sphere", hash) == std::string::npos)
        fail(lineno, "Atoms section is not atom_style sphere");
      continue;
    }
    if (section.empty()) {
      if (tok.size() == 2 && tok[1] == "atoms") natoms = whole(tok[0]);
      if (tok.size() == 4 && tok[2] == "xlo") { xlo = real(tok[0]); xhi = real(tok[1]); have_x = true; }
      if (tok.size() == 4 && tok[2] == "ylo") { ylo = real(tok[0]); yhi = real(tok[1]); have_y = true; }
    } else if (section == "Atoms") {
      if (tok.size() < 7) fail(lineno, "expected id type diameter density x y z");
      LammpsAtom a{static_cast<int>(whole(tok[1])), real(tok[2]), real(tok[3]), Vec3(real(tok[4]), real(tok[5]), real(tok[6]))};
      atoms[whole(tok[0])] = a;
    } else if (section == "Velocities") {
      if (tok.size() < 7) fail(lineno, "expected id vx vy vz wx wy wz");
      auto it = atoms.find(whole(tok[0]));
      if (it == atoms.end()) fail(lineno, "velocity of unknown atom " + tok[0]);
      it->second.v = Vec3(real(tok[1]), real(tok[2]), real(tok[3]));
      it->second.w = Vec3(real(tok[4]), real(tok[5]), real(tok[6]));
    }
  }
  if (!have_x || !have_y) fail(lineno, "missing xlo xhi or ylo yhi");
  if (natoms >= 0 && static_cast<long>(atoms.size()) != natoms)
    fail(lineno, "header says " + std::to_string(natoms) + " atoms, found " + std::to_string(atoms.size()));
  data.lines = lineno;
  return data;
}

}  // namespace

Scene read_lammps_data(std::istream& in, const ModelParams& model, const std::string& name,
                       const LammpsTypes& types) {
  const LammpsData data = parse_lammps_data(in, name);
  const int lineno = data.lines;
  auto fail = [&](int line, const std::string& what) { data_error(name, line, what); };
  const auto& atoms = data.atoms;
  const double xlo = data.xlo, xhi = data.xhi, ylo = data.ylo, yhi = data.yhi;
  Scene s;
  s.model = model;
  s.box.lx = xhi - xlo;
  s.box.ly = yhi - ylo;
  double zb = 0, zt = 0, rb = 0, rt = 0;
  std::size_t nb = 0, nt = 0;
  for (const auto& [id, a] : atoms) {
    if (a.type == types.bottom) { zb += a.x.z(); rb += 0.5 * a.d; ++nb; }
    if (a.type == types.top) { zt += a.x.z(); rt += 0.5 * a.d; ++nt; }
  }
  if (nb == 0 || nt == 0) fail(lineno, "no bottom (type " + std::to_string(types.bottom) + ") or top (type " +
                                           std::to_string(types.top) + ") plate atoms");
  const double z0 = zb / nb + rb / nb;  // bottom plate's inner face
  s.box.lz = zt / nt - rt / nt - z0;
  const Vec3 origin(xlo, ylo, z0);
  Vec2 top_v = Vec2::Zero();
  for (const auto& [id, a] : atoms) {
    const double mass = a.rho * std::numbers::pi / 6.0 * a.d * a.d * a.d;
    const Vec3 x = s.box.wrap(a.x - origin);
    if (a.type == types.grain) {
      s.grains.add(x, a.d, mass);
      s.grains.v.back() = a.v;
      s.grains.omega.back() = a.w;
    } else if (a.type == types.bottom) {
      s.bottom.add(x, a.d, mass);
    } else if (a.type == types.top) {
      s.top.add(x, a.d, mass);
      top_v = a.v.head<2>();
    } else {
      fail(lineno, "atom " + std::to_string(id) + " has type " + std::to_string(a.type) +
                       ", which is neither grain, bottom nor top plate");
    }
  }
  s.top.velocity = top_v;
  try {
    validate(s);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(name + ": " + e.what());
  }
  return s;
}

Scene read_lammps_data(const std::string& path, const ModelParams& model, const LammpsTypes& types) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument(path + ": cannot open LAMMPS data file");
  return read_lammps_data(in, model, path, types);
}

Scene read_scene_file(const std::string& path, const ModelParams& model_for_lammps) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument(path + ": cannot open scene file");
  char c = 0;
  while (in.get(c) && std::isspace(static_cast<unsigned char>(c))) {}
  in.close();
  return c == '{' ? read_scene_json(path) : read_lammps_data(path, model_for_lammps);
}

}  // namespace jamfarm
