#pragma once
// Reads a JSON document field by field with errors a user can act on: each
// names the file, the JSON path and what was expected, and an unknown key
// suggests the nearest valid one. Campaign specs and scene files both read
// through it.
#include <limits>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/vec.hpp"

namespace jamfarm {

// A bad input file: "file: JSON path: what was expected".
struct InputError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

class JsonReader {
 public:
  static constexpr double kAny = std::numeric_limits<double>::infinity();

  explicit JsonReader(std::string file) : file_(std::move(file)) {}
  [[noreturn]] void fail(const std::string& path, const std::string& what) const;
  // Every key of object j (at path) must be in `allowed`.
  void only_keys(const nlohmann::json& j, const std::string& path, const std::set<std::string>& allowed) const;
  const nlohmann::json* find(const nlohmann::json& j, const char* key) const {
    return j.contains(key) ? &j.at(key) : nullptr;
  }
  // A key that must be there.
  const nlohmann::json& at(const nlohmann::json& j, const std::string& path, const char* key) const;

  // A number in [lo, hi] ((lo, hi] if lo_open); without a range, any number.
  double number(const nlohmann::json& j, const std::string& path) const { return number(j, path, -kAny, kAny); }
  double number(const nlohmann::json& j, const std::string& path, double lo, double hi, bool lo_open = false) const;
  double number(const nlohmann::json& obj, const std::string& path, const char* key, double fallback, double lo,
                double hi, bool lo_open = false) const;
  long integer(const nlohmann::json& j, const std::string& path, long lo, long hi) const;
  long integer(const nlohmann::json& obj, const std::string& path, const char* key, long fallback, long lo,
               long hi) const;
  bool boolean(const nlohmann::json& obj, const std::string& path, const char* key, bool fallback) const;
  std::string choice(const nlohmann::json& obj, const std::string& path, const char* key, const std::string& fallback,
                     const std::vector<std::string>& allowed) const;

  Vec2 vec2(const nlohmann::json& j, const std::string& path) const;
  Vec3 vec3(const nlohmann::json& j, const std::string& path) const;
  std::vector<Vec3> vec3s(const nlohmann::json& j, const std::string& path) const;
  // n numbers: an array of n, or one number for all.
  std::vector<double> numbers(const nlohmann::json& j, const std::string& path, std::size_t n) const;

  const std::string& file() const { return file_; }

 private:
  std::string file_;
};

// Edit distance, for "did you mean".
std::size_t edit_distance(const std::string& a, const std::string& b);

}  // namespace jamfarm
