#pragma once
// Reads a JSON document field by field with errors a user can act on: each
// names the file, the JSON path and what was expected, and an unknown key
// suggests the nearest valid one.
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace jamfarm {

struct SpecError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

class SpecReader {
 public:
  explicit SpecReader(std::string file) : file_(std::move(file)) {}
  [[noreturn]] void fail(const std::string& path, const std::string& what) const;
  // Every key of object j (at path) must be in `allowed`.
  void only_keys(const nlohmann::json& j, const std::string& path, const std::set<std::string>& allowed) const;
  const nlohmann::json* find(const nlohmann::json& j, const char* key) const {
    return j.contains(key) ? &j.at(key) : nullptr;
  }
  double number(const nlohmann::json& j, const std::string& path, double lo, double hi, bool lo_open = false) const;
  double number(const nlohmann::json& obj, const std::string& path, const char* key, double fallback, double lo,
                double hi, bool lo_open = false) const;
  long integer(const nlohmann::json& j, const std::string& path, long lo, long hi) const;
  long integer(const nlohmann::json& obj, const std::string& path, const char* key, long fallback, long lo,
               long hi) const;
  bool boolean(const nlohmann::json& obj, const std::string& path, const char* key, bool fallback) const;
  std::string choice(const nlohmann::json& obj, const std::string& path, const char* key, const std::string& fallback,
                     const std::vector<std::string>& allowed) const;
  const std::string& file() const { return file_; }

 private:
  std::string file_;
};

// Edit distance, for "did you mean".
std::size_t edit_distance(const std::string& a, const std::string& b);

}  // namespace jamfarm
