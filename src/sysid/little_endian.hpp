#pragma once
// Private: fixed-width little-endian values read from a byte buffer, whatever the host's byte
// order and the value's alignment (both autopilot log formats are little-endian and packed).
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <type_traits>

namespace mavmpc::detail {

inline std::uint64_t read_le_bits(const unsigned char* p, std::size_t bytes) {
  std::uint64_t v = 0;
  for (std::size_t i = bytes; i-- > 0;) v = (v << 8) | p[i];
  return v;
}

/// The T stored little-endian at p (p must hold sizeof(T) bytes).
template <class T>
T read_le(const unsigned char* p) {
  static_assert(std::is_arithmetic_v<T> && sizeof(T) <= 8);
  using Bits = std::conditional_t<
      sizeof(T) == 1, std::uint8_t,
      std::conditional_t<sizeof(T) == 2, std::uint16_t,
                         std::conditional_t<sizeof(T) == 4, std::uint32_t, std::uint64_t>>>;
  const Bits bits = static_cast<Bits>(read_le_bits(p, sizeof(T)));
  T value;
  std::memcpy(&value, &bits, sizeof(T));
  return value;
}

}  // namespace mavmpc::detail
