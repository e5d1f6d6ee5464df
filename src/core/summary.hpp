#pragma once
// Run summary: every figure of a run under a dotted key ("surface.vertices",
// "timing.surface_s"), written as one JSON object so runs compare by program.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

namespace octometric {

class Summary {
 public:
  /// Sets `key` (dotted path, e.g. "surface.vertices") to `value`; nested objects are
  /// created as needed, so "a.b" and "a.c" share the object "a".
  template <typename T>
  void set(const std::string& key, const T& value) {
    json_[nlohmann::json::json_pointer(pointer(key))] = value;
  }
  /// Value at a dotted key; throws octometric::Error if absent.
  const nlohmann::json& at(const std::string& key) const;
  bool contains(const std::string& key) const;

  const nlohmann::json& json() const { return json_; }

  /// Writes the summary (pretty-printed) atomically: a temporary file renamed into place.
  void write(const std::filesystem::path& path) const;

 private:
  static std::string pointer(const std::string& dotted);
  nlohmann::json json_ = nlohmann::json::object();
};

}  // namespace octometric
