#pragma once
// Output files appear whole or not at all: written under a temporary name beside the
// target and renamed into place once complete.
#include <filesystem>
#include <functional>
#include <ostream>
#include <string>
#include <vector>

namespace octometric {

/// Calls `write(stream)` on a temporary file beside `path`, then renames it to `path`.
/// On any exception the temporary file is removed and the exception propagates.
void write_file_atomically(const std::filesystem::path& path,
                           const std::function<void(std::ostream&)>& write);

/// A temporary path beside `path` (same folder, so rename is atomic).
std::filesystem::path temporary_sibling(const std::filesystem::path& path);

/// Renames `tmp` onto `path`, throwing octometric::Error naming both on failure.
void commit_temporary(const std::filesystem::path& tmp, const std::filesystem::path& path);

}  // namespace octometric

namespace octometric {

/// The output folder of a run. Files are registered as they are named; unless commit()
/// is called, the destructor removes every registered file and the folders it created,
/// so a failed run leaves nothing behind.
class OutputDirectory {
 public:
  explicit OutputDirectory(std::filesystem::path dir) : dir_(std::move(dir)) {}
  OutputDirectory(const OutputDirectory&) = delete;
  OutputDirectory& operator=(const OutputDirectory&) = delete;
  ~OutputDirectory();

  /// Creates the folder (and parents); throws octometric::Error naming it on failure.
  void create();
  /// Path of `name` inside the folder, registered for removal on failure.
  std::filesystem::path file(const std::string& name);
  /// The run succeeded: keep everything.
  void commit() { committed_ = true; }
  const std::filesystem::path& path() const { return dir_; }

 private:
  std::filesystem::path dir_;
  std::vector<std::filesystem::path> files_;
  std::vector<std::filesystem::path> created_dirs_;
  bool committed_ = false;
};

}  // namespace octometric
