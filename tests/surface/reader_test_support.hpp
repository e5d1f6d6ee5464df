#pragma once
// Shared by the mesh reader tests: a scratch folder for fixture files and a matcher on
// exception messages.
#include <catch2/catch.hpp>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include "temp_dir.hpp"

namespace octometric::testing {

/// A fresh temporary folder (removed with its contents) that fixture files are written to.
class ScratchDir : public TempDir {
 public:
  using TempDir::TempDir;
  /// Writes `bytes` verbatim to the file `name` in the folder; returns its path.
  std::filesystem::path write(const std::string& name, const std::string& bytes) const {
    const auto file = *this / name;
    std::ofstream(file, std::ios::binary).write(bytes.data(), std::streamsize(bytes.size()));
    return file;
  }
};

/// The exception message is one line and contains every part.
class MessageContains : public Catch::MatcherBase<std::exception> {
 public:
  explicit MessageContains(std::vector<std::string> parts) : parts_(std::move(parts)) {}
  bool match(const std::exception& e) const override {
    const std::string what = e.what();
    if (what.find('\n') != std::string::npos) return false;
    for (const auto& p : parts_)
      if (what.find(p) == std::string::npos) return false;
    return true;
  }
  std::string describe() const override {
    std::string d = "is one line and contains";
    for (const auto& p : parts_) d += " '" + p + "'";
    return d;
  }

 private:
  std::vector<std::string> parts_;
};

}  // namespace octometric::testing
