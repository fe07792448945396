#pragma once
// The shape of an LCM struct on the wire, and the check that walks bytes by it before lcm-gen's
// decoder sees them. The shapes themselves are generated at build time from lcmtypes/*.lcm by
// scripts/generate_wire_shapes.py (<swarmbuild_v1/wire_shapes.hpp>): no hand-kept copy of the
// types. Internal to swarmbuild::bus (message_codec.cpp and its tests).

#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

namespace swarmbuild {

struct WireStruct;

/// One field of an LCM struct as it lies on the wire (big-endian, packed, no tags): `length`
/// elements (1 for a scalar, N for `T name[N]`), or, when `lengthFrom >= 0`, a variable array
/// whose length is the value of the struct's count `lengthFrom` (an earlier kCount field).
struct WireField {
  enum class Kind : uint8_t {
    kBytes,   ///< `bytes` fixed bytes per element: numbers, booleans, bytes, fixed-size structs
    kCount,   ///< a scalar signed integer `bytes` wide that sizes later arrays: count `countIndex`
    kString,  ///< per element: an int32 length (the NUL included, >= 1), then that many bytes
    kStruct,  ///< per element: one `*shape`, a struct whose size varies, walked field by field
  };
  std::string_view name;  ///< as in the .lcm file
  Kind kind = Kind::kBytes;
  int32_t bytes = 0;                  ///< kBytes: of one element; kCount: 1, 2, 4 or 8
  int32_t length = 1;                 ///< elements, when lengthFrom < 0
  int32_t lengthFrom = -1;            ///< >= 0: a variable array; its length is that count
  int32_t countIndex = -1;            ///< kCount: which of the struct's counts it holds
  const WireStruct* shape = nullptr;  ///< kStruct: the element's shape
};

/// An LCM struct on the wire (after the 8-byte fingerprint, for a whole message).
struct WireStruct {
  std::string_view name;              ///< as T::getTypeName() gives it: "site_set_t"
  std::span<const WireField> fields;  ///< in the order of the .lcm file
  int32_t minBytes = 0;     ///< its encoded size with every variable array and string empty
  int32_t fixedBytes = -1;  ///< its encoded size when that never varies; -1 when it does
  int32_t counts = 0;       ///< its kCount fields
};

/// Checks that bytes[offset, bytes.size()) hold exactly one `shape`: every field is there,
/// every string length (1 or more, NUL included) and array length (0 or more) fits the bytes
/// that follow, nested structs are walked the same way, and no byte is left over. Throws Error
/// naming `channel`, `type` (the full LCM type name, for the text), the field and the byte.
/// Once it passed, lcm-gen's decoder reads no byte outside `bytes` and allocates at most a
/// small multiple of bytes.size(). Thread safe; allocates only for structs with counts.
void checkWireShape(const WireStruct& shape, std::span<const uint8_t> bytes, std::size_t offset,
                    std::string_view channel, std::string_view type);

}  // namespace swarmbuild
