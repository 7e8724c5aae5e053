#pragma once
// Readers of JSON result fields with messages "<file>: <field.path>: <problem>" (InvalidInput),
// shared by the result readers of this layer (private to src/formats).
#include <nlohmann/json.hpp>

#include <cmath>
#include <string>

#include "safeset/core/error.hpp"

namespace safeset {
namespace {

/// Field paths: a file's root is "<file>: ", children are joined with '.'.
inline std::string sub(const std::string& path, const std::string& key) {
  if (path.empty() || (path.size() >= 2 && path.compare(path.size() - 2, 2, ": ") == 0)) return path + key;
  return path + "." + key;
}

[[noreturn]] inline void fail(const std::string& path, const std::string& problem) {
  const bool root = path.size() >= 2 && path.compare(path.size() - 2, 2, ": ") == 0;
  throw Error(ErrorCode::InvalidInput, (root ? path : path + ": ") + problem);
}

inline const nlohmann::json& member(const nlohmann::json& j, const std::string& path, const char* key) {
  if (!j.is_object()) fail(path, "expected an object");
  const auto it = j.find(key);
  if (it == j.end()) fail(sub(path, key), "missing field");
  return *it;
}

inline const nlohmann::json* optionalMember(const nlohmann::json& j, const char* key) {
  const auto it = j.find(key);
  return it == j.end() || it->is_null() ? nullptr : &*it;
}

inline std::string stringAt(const nlohmann::json& j, const std::string& path) {
  if (!j.is_string()) fail(path, std::string("expected a string, got ") + j.type_name());
  return j.get<std::string>();
}

inline double numberAt(const nlohmann::json& j, const std::string& path) {
  if (!j.is_number()) fail(path, std::string("expected a number, got ") + j.type_name());
  const double v = j.get<double>();
  if (!std::isfinite(v)) fail(path, "is not finite");
  return v;
}

inline int integerAt(const nlohmann::json& j, const std::string& path, int min, int max) {
  const double v = numberAt(j, path);
  if (v != std::floor(v) || v < min || v > max) {
    fail(path, "expected an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "]");
  }
  return static_cast<int>(v);
}

}  // namespace
}  // namespace safeset
