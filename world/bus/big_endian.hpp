#pragma once
// Reading big-endian integers from bytes (LCM's byte order, on the wire and in event logs).
// Internal to swarmbuild::bus.

#include <cstddef>
#include <cstdint>
#include <span>

namespace swarmbuild {

/// The unsigned integer in the `width` bytes (1 to 8) at bytes[offset], most significant byte
/// first. The caller checks that those bytes are there.
inline uint64_t readBigEndian(std::span<const uint8_t> bytes, std::size_t offset, int width) {
  uint64_t v = 0;
  for (int i = 0; i < width; ++i) v = (v << 8) | bytes[offset + static_cast<std::size_t>(i)];
  return v;
}

/// The two's-complement signed integer in the `width` bytes (1, 2, 4 or 8) at bytes[offset]:
/// an LCM int8_t, int16_t, int32_t or int64_t. The caller checks that those bytes are there.
inline int64_t readBigEndianSigned(std::span<const uint8_t> bytes, std::size_t offset, int width) {
  const uint64_t v = readBigEndian(bytes, offset, width);
  if (width >= 8) return static_cast<int64_t>(v);
  const uint64_t sign = uint64_t{1} << (8 * width - 1);
  // (v ^ sign) - sign extends the sign bit without a shift of a negative value.
  return static_cast<int64_t>(v ^ sign) - static_cast<int64_t>(sign);
}

}  // namespace swarmbuild
