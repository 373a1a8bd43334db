#pragma once
// A JSON object's plain fields as one table: each row is a field's key, the
// member it fills and its range. The table drives the reading, the unknown-key
// check and the writing, so that a field is written once (campaign specs,
// scene files). Fields whose reading needs more than a range (choices, nested
// objects, defaults that depend on the origin) are read beside the table.
#include <cmath>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <variant>
#include <vector>

#include "engine/json_reader.hpp"

namespace jamfarm {

template <class S>
struct JsonField {
  std::string key;
  std::variant<double S::*, int S::*, bool S::*> member;
  double lo = -JsonReader::kAny, hi = JsonReader::kAny;  // integers: [lo, hi]
  bool lo_open = false;
  // The default when the key is absent, if it depends on fields read before
  // it (kt = 2/7 kn); otherwise the member's value stays.
  double (*fallback)(const S&) = nullptr;
};

template <class S>
using JsonFields = std::vector<JsonField<S>>;

template <class S>
std::set<std::string> field_keys(const JsonFields<S>& table, std::set<std::string> extra = {}) {
  for (const auto& f : table) extra.insert(f.key);
  return extra;
}

// Fills s from the keys of object j (at path) that the table names, in table order.
template <class S>
void read_fields(const JsonReader& r, const nlohmann::json& j, const std::string& path,
                      const JsonFields<S>& table, S& s) {
  for (const auto& f : table) {
    if (auto* d = std::get_if<double S::*>(&f.member)) {
      const double fallback = f.fallback ? f.fallback(s) : s.*(*d);
      s.*(*d) = r.number(j, path, f.key.c_str(), fallback, f.lo, f.hi, f.lo_open);
    } else if (auto* i = std::get_if<int S::*>(&f.member)) {
      s.*(*i) = static_cast<int>(r.integer(j, path, f.key.c_str(), s.*(*i), std::lround(f.lo), std::lround(f.hi)));
    } else {
      auto* b = std::get_if<bool S::*>(&f.member);
      s.*(*b) = r.boolean(j, path, f.key.c_str(), s.*(*b));
    }
  }
}

// Writes every field of the table into out, with its JSON type (an int stays an integer).
template <class S>
void write_fields(const JsonFields<S>& table, const S& s, nlohmann::json& out) {
  for (const auto& f : table)
    std::visit([&](auto member) { out[f.key] = s.*member; }, f.member);
}

}  // namespace jamfarm
