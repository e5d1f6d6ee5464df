#include "surface/input_file.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>

#include "core/error.hpp"

namespace octometric::surface::detail {

namespace {
struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};
}  // namespace

std::string read_whole_file(const std::filesystem::path& path) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) throw_in_file(path, "no such file");
  if (std::filesystem::is_directory(status))
    throw_in_file(path, "is a directory, not a surface file");
  if (!std::filesystem::is_regular_file(status)) throw_in_file(path, "not a regular file");
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) throw_in_file(path, "cannot get the file size (" + ec.message() + ")");
  if (size == 0) throw_in_file(path, "empty file");
  if (size >= std::numeric_limits<std::size_t>::max() / 2)
    throw_in_file(path, "file of " + std::to_string(size) + " bytes is too large to read");

  std::unique_ptr<std::FILE, FileCloser> file(std::fopen(path.c_str(), "rb"));
  if (!file) throw_in_file(path, std::string("cannot open (") + std::strerror(errno) + ")");
  std::string bytes;
  bytes.resize(static_cast<std::size_t>(size));
  const std::size_t got = std::fread(bytes.data(), 1, bytes.size(), file.get());
  if (got != bytes.size())
    throw_in_file(path, "read " + std::to_string(got) + " of " + std::to_string(size) +
                            " bytes (file truncated while reading, or a read error)");
  // A file that grew while we read it would be parsed half old, half new.
  if (std::fgetc(file.get()) != EOF) throw_in_file(path, "file grew while it was being read");
  return bytes;
}

void throw_at_line(const std::filesystem::path& path, std::int64_t line, std::string_view message) {
  throw BadInput(path.string() + ": line " + std::to_string(line) + ": " + std::string(message));
}

void throw_at_byte(const std::filesystem::path& path, std::uint64_t offset,
                   std::string_view message) {
  throw BadInput(path.string() + ": byte offset " + std::to_string(offset) + ": " +
                 std::string(message));
}

void throw_in_file(const std::filesystem::path& path, std::string_view message) {
  throw BadInput(path.string() + ": " + std::string(message));
}

std::string quote_token(std::string_view token) {
  if (token.empty()) return "end of file";
  constexpr std::size_t max_shown = 40;
  std::string out = "'";
  for (std::size_t i = 0; i < token.size() && i < max_shown; ++i) {
    const auto c = static_cast<unsigned char>(token[i]);
    if (c >= 0x20 && c < 0x7f) {
      out += static_cast<char>(c);
    } else {
      static constexpr char hex[] = "0123456789abcdef";
      out += "\\x";
      out += hex[c >> 4];
      out += hex[c & 15];
    }
  }
  if (token.size() > max_shown) out += "...";
  out += "'";
  return out;
}

}  // namespace octometric::surface::detail
