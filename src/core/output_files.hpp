#pragma once
// Output files appear whole or not at all: written under a temporary name beside the
// target and renamed into place once complete.
#include <filesystem>
#include <functional>
#include <ostream>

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
