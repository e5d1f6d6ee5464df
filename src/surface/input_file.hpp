#pragma once
// What the surface readers share about their input file: reading it whole into memory,
// and one-line BadInput messages that start with the path and name the line (text) or
// byte offset (binary) of the problem.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace octometric::surface::detail {

/// The whole content of `path`, read at once (the size is known up front, so there is a
/// single allocation). Throws BadInput naming the path for a missing, unreadable,
/// non-regular or empty file, or one whose size changes while it is read.
std::string read_whole_file(const std::filesystem::path& path);

/// Throws BadInput "<path>: line <line>: <message>".
[[noreturn]] void throw_at_line(const std::filesystem::path& path, std::int64_t line,
                                std::string_view message);

/// Throws BadInput "<path>: byte offset <offset>: <message>".
[[noreturn]] void throw_at_byte(const std::filesystem::path& path, std::uint64_t offset,
                                std::string_view message);

/// Throws BadInput "<path>: <message>".
[[noreturn]] void throw_in_file(const std::filesystem::path& path, std::string_view message);

/// `token` for a message: quoted, at most 40 characters, non-printable bytes as \xNN so
/// the message stays one line; "end of file" for an empty token.
std::string quote_token(std::string_view token);

}  // namespace octometric::surface::detail
