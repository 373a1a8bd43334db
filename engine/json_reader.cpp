#include "engine/json_reader.hpp"

#include <algorithm>
#include <sstream>

namespace jamfarm {

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j)
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

void JsonReader::fail(const std::string& path, const std::string& what) const {
  throw InputError(file_ + ": " + path + ": " + what);
}

void JsonReader::only_keys(const nlohmann::json& j, const std::string& path,
                           const std::set<std::string>& allowed) const {
  if (!j.is_object()) fail(path, "expected an object");
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (allowed.count(it.key())) continue;
    std::string best;
    std::size_t best_d = 1000;
    for (const auto& a : allowed) {
      const std::size_t d = edit_distance(it.key(), a);
      if (d < best_d) {
        best_d = d;
        best = a;
      }
    }
    std::string list;
    for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
    if (best_d <= std::max<std::size_t>(2, it.key().size() / 3))
      fail(path + "." + it.key(), "unknown key; did you mean \"" + best + "\"? (valid: " + list + ")");
    fail(path + "." + it.key(), "unknown key (valid: " + list + ")");
  }
}

const nlohmann::json& JsonReader::at(const nlohmann::json& j, const std::string& path, const char* key) const {
  if (!j.is_object()) fail(path, "expected an object");
  if (!j.contains(key)) fail(path, std::string("missing key \"") + key + "\"");
  return j.at(key);
}

double JsonReader::number(const nlohmann::json& j, const std::string& path, double lo, double hi,
                          bool lo_open) const {
  if (!j.is_number()) fail(path, "expected a number, got " + std::string(j.type_name()));
  const double v = j.get<double>();
  if (lo == -kAny && hi == kAny) return v;
  if ((lo_open ? !(v > lo) : !(v >= lo)) || !(v <= hi)) {
    std::ostringstream os;
    os << v << " is out of range: expected " << (lo_open ? "> " : ">= ") << lo << " and <= " << hi;
    fail(path, os.str());
  }
  return v;
}

double JsonReader::number(const nlohmann::json& obj, const std::string& path, const char* key, double fallback,
                          double lo, double hi, bool lo_open) const {
  const auto* v = find(obj, key);
  return v ? number(*v, path + "." + key, lo, hi, lo_open) : fallback;
}

long JsonReader::integer(const nlohmann::json& j, const std::string& path, long lo, long hi) const {
  if (!j.is_number_integer()) fail(path, "expected an integer, got " + std::string(j.dump()));
  const long v = j.get<long>();
  if (v < lo || v > hi) fail(path, std::to_string(v) + " is out of range [" + std::to_string(lo) + ", " +
                                       std::to_string(hi) + "]");
  return v;
}

long JsonReader::integer(const nlohmann::json& obj, const std::string& path, const char* key, long fallback, long lo,
                         long hi) const {
  const auto* v = find(obj, key);
  return v ? integer(*v, path + "." + key, lo, hi) : fallback;
}

bool JsonReader::boolean(const nlohmann::json& obj, const std::string& path, const char* key, bool fallback) const {
  const auto* v = find(obj, key);
  if (!v) return fallback;
  if (!v->is_boolean()) fail(path + "." + key, "expected true or false");
  return v->get<bool>();
}

std::string JsonReader::choice(const nlohmann::json& obj, const std::string& path, const char* key,
                               const std::string& fallback, const std::vector<std::string>& allowed) const {
  const auto* v = find(obj, key);
  if (!v) return fallback;
  std::string list;
  for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
  if (!v->is_string()) fail(path + "." + key, "expected one of: " + list);
  const std::string s = v->get<std::string>();
  if (std::find(allowed.begin(), allowed.end(), s) == allowed.end())
    fail(path + "." + key, "\"" + s + "\" is not one of: " + list);
  return s;
}

Vec2 JsonReader::vec2(const nlohmann::json& j, const std::string& path) const {
  if (!j.is_array() || j.size() != 2) fail(path, "expected [x, y]");
  return {number(j[0], path + "[0]"), number(j[1], path + "[1]")};
}

Vec3 JsonReader::vec3(const nlohmann::json& j, const std::string& path) const {
  if (!j.is_array() || j.size() != 3) fail(path, "expected [x, y, z]");
  return {number(j[0], path + "[0]"), number(j[1], path + "[1]"), number(j[2], path + "[2]")};
}

std::vector<Vec3> JsonReader::vec3s(const nlohmann::json& j, const std::string& path) const {
  if (!j.is_array()) fail(path, "expected an array of [x, y, z]");
  std::vector<Vec3> out;
  for (std::size_t k = 0; k < j.size(); ++k) out.push_back(vec3(j[k], path + "[" + std::to_string(k) + "]"));
  return out;
}

std::vector<double> JsonReader::numbers(const nlohmann::json& j, const std::string& path, std::size_t n) const {
  if (j.is_number()) return std::vector<double>(n, j.get<double>());
  if (!j.is_array() || j.size() != n) fail(path, "expected a number or an array of " + std::to_string(n));
  std::vector<double> out;
  for (std::size_t k = 0; k < j.size(); ++k) out.push_back(number(j[k], path + "[" + std::to_string(k) + "]"));
  return out;
}

}  // namespace jamfarm
