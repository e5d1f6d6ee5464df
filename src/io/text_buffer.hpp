#pragma once
// Internal to io: the text writers' output buffer — numbers as the shortest text that
// reads back to the same value (std::to_chars), flushed to the stream in 1 MiB pieces so
// memory stays bounded whatever the mesh size.
#include <charconv>
#include <ostream>
#include <string>

namespace octometric::io::detail {

inline void append(std::string& out, double v) {
  char b[32];
  const auto r = std::to_chars(b, b + sizeof b, v);
  out.append(b, size_t(r.ptr - b));
}

inline void append(std::string& out, long long v) {
  char b[24];
  const auto r = std::to_chars(b, b + sizeof b, v);
  out.append(b, size_t(r.ptr - b));
}

inline constexpr size_t kFlushBytes = size_t(1) << 20;

/// Writes `buf` to `out` and empties it once it holds kFlushBytes (always when `force`).
inline void flush_if_full(std::string& buf, std::ostream& out, bool force = false) {
  if (!force && buf.size() < kFlushBytes) return;
  out.write(buf.data(), std::streamsize(buf.size()));
  buf.clear();
}

}  // namespace octometric::io::detail
