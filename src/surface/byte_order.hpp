#pragma once
// Loads and stores of numbers at any (unaligned) address in a byte buffer, in a given
// byte order: memcpy plus an explicit byte swap, so there are no misaligned reads or
// aliasing violations whatever the host.
#include <bit>
#include <cstdint>
#include <cstring>
#include <type_traits>

namespace octometric::surface::detail {

template <std::size_t N>
struct UnsignedOfSize;
template <>
struct UnsignedOfSize<1> {
  using type = std::uint8_t;
};
template <>
struct UnsignedOfSize<2> {
  using type = std::uint16_t;
};
template <>
struct UnsignedOfSize<4> {
  using type = std::uint32_t;
};
template <>
struct UnsignedOfSize<8> {
  using type = std::uint64_t;
};

template <class U>
constexpr U byte_swap(U u) {
  if constexpr (sizeof(U) == 1) {
    return u;
  } else {
    U r = 0;
    for (std::size_t i = 0; i < sizeof(U); ++i) {
      r = static_cast<U>((r << 8) | (u & 0xffu));
      u = static_cast<U>(u >> 8);
    }
    return r;
  }
}

/// The T stored at `p` (any alignment) in little-endian (big_endian = false) or
/// big-endian order. T is an arithmetic type of size 1, 2, 4 or 8.
template <class T>
T load(const char* p, bool big_endian) {
  static_assert(std::is_arithmetic_v<T>);
  using U = typename UnsignedOfSize<sizeof(T)>::type;
  U u;
  std::memcpy(&u, p, sizeof(U));
  if (big_endian != (std::endian::native == std::endian::big)) u = byte_swap(u);
  return std::bit_cast<T>(u);
}

/// Stores `value` at `p` (any alignment) in little-endian order.
template <class T>
void store_little_endian(char* p, T value) {
  static_assert(std::is_arithmetic_v<T>);
  using U = typename UnsignedOfSize<sizeof(T)>::type;
  U u = std::bit_cast<U>(value);
  if constexpr (std::endian::native == std::endian::big) u = byte_swap(u);
  std::memcpy(p, &u, sizeof(U));
}

}  // namespace octometric::surface::detail
