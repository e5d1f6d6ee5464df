#pragma once
// The .omf file's digest (64-bit FNV-1a over every byte before it), written out here
// independently of src/metric/field.cpp so that tests which forge files check the format,
// not the implementation.
#include <cstddef>
#include <cstdint>

namespace octometric::testing {

inline std::uint64_t fnv1a(const char* data, size_t n) {
  std::uint64_t h = 1469598103934665603ULL;
  for (size_t i = 0; i < n; ++i) {
    h ^= std::uint8_t(data[i]);
    h *= 1099511628211ULL;
  }
  return h;
}

}  // namespace octometric::testing
