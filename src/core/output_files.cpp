#include "core/output_files.hpp"

#include <unistd.h>

#include <atomic>
#include <fstream>
#include <string>
#include <system_error>

#include "core/error.hpp"

namespace octometric {

std::filesystem::path temporary_sibling(const std::filesystem::path& path) {
  static std::atomic<unsigned> counter{0};
  // Appended piece by piece: GCC 12 warns (-Wrestrict, a false positive) on
  // `"." + std::string&&` in optimised builds.
  std::string name(".");
  name += path.filename().string();
  name += ".tmp";
  name += std::to_string(::getpid());
  name += '.';
  name += std::to_string(counter++);
  return path.parent_path() / name;
}

void commit_temporary(const std::filesystem::path& tmp, const std::filesystem::path& path) {
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw Error(path.string() + ": cannot write output file (" + ec.message() + ")");
  }
}

void write_file_atomically(const std::filesystem::path& path,
                           const std::function<void(std::ostream&)>& write) {
  const auto tmp = temporary_sibling(path);
  try {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw Error(path.string() + ": cannot open output file for writing");
    write(out);
    out.flush();
    if (!out) throw Error(path.string() + ": write failed (disk full?)");
  } catch (...) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw;
  }
  commit_temporary(tmp, path);
}

}  // namespace octometric

namespace octometric {

OutputDirectory::~OutputDirectory() {
  if (committed_) return;
  std::error_code ec;
  for (const auto& f : files_) std::filesystem::remove(f, ec);
  // Innermost first; remove() leaves a folder that still holds someone else's files.
  for (auto it = created_dirs_.rbegin(); it != created_dirs_.rend(); ++it)
    std::filesystem::remove(*it, ec);
}

void OutputDirectory::create() {
  std::vector<std::filesystem::path> missing;
  for (auto p = dir_; !p.empty() && !std::filesystem::exists(p); p = p.parent_path()) {
    missing.push_back(p);
    if (p == p.parent_path()) break;
  }
  std::error_code ec;
  std::filesystem::create_directories(dir_, ec);
  if (ec || !std::filesystem::is_directory(dir_))
    throw Error(dir_.string() + ": cannot create output folder" +
                (ec ? " (" + ec.message() + ")" : std::string(" (a file has that name)")));
  created_dirs_.assign(missing.rbegin(), missing.rend());
}

std::filesystem::path OutputDirectory::file(const std::string& name) {
  files_.push_back(dir_ / name);
  return files_.back();
}

}  // namespace octometric
