#include "world/bus/wire_shape.hpp"

#include "maps/error.hpp"
#include "world/bus/big_endian.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <vector>

namespace swarmbuild {
namespace {

// One walk over one message's bytes; `pos` moves forward only.
class WireWalk {
 public:
  WireWalk(std::span<const uint8_t> bytes, std::size_t pos, std::string_view channel,
           std::string_view type)
      : bytes_(bytes), pos_(pos), channel_(channel), type_(type) {}

  std::size_t pos() const { return pos_; }

  void walk(const WireStruct& shape) {
    // Counts are per struct: a nested struct's arrays read the nested struct's counts.
    std::vector<int64_t> counts(static_cast<std::size_t>(shape.counts));
    for (const WireField& f : shape.fields) {
      const std::size_t elements =
          f.lengthFrom < 0 ? static_cast<std::size_t>(f.length)
                           : arrayLength(shape, f, counts[static_cast<std::size_t>(f.lengthFrom)]);
      switch (f.kind) {
        case WireField::Kind::kBytes:
          skip(shape, f, elements * static_cast<std::size_t>(f.bytes));
          break;
        case WireField::Kind::kCount:
          need(shape, f, static_cast<std::size_t>(f.bytes));
          counts[static_cast<std::size_t>(f.countIndex)] =
              readBigEndianSigned(bytes_, pos_, f.bytes);
          pos_ += static_cast<std::size_t>(f.bytes);
          break;
        case WireField::Kind::kString:
          for (std::size_t i = 0; i < elements; ++i) checkString(shape, f);
          break;
        case WireField::Kind::kStruct:
          for (std::size_t i = 0; i < elements; ++i) walk(*f.shape);
          break;
      }
    }
  }

 private:
  std::size_t left() const { return bytes_.size() - pos_; }

  // The smallest encoding of one element of `f`: what bounds an array's length by the bytes.
  static std::size_t elementMinBytes(const WireField& f) {
    switch (f.kind) {
      case WireField::Kind::kString:
        return 5;  // int32 length, then the NUL
      case WireField::Kind::kStruct:
        return static_cast<std::size_t>(f.shape->minBytes);
      default:
        return static_cast<std::size_t>(f.bytes);
    }
  }

  // A variable array's length, refused when negative or longer than the bytes left could
  // hold: lcm-gen's decoder resizes the array to it before reading one element.
  std::size_t arrayLength(const WireStruct& shape, const WireField& f, int64_t count) const {
    const std::size_t per = std::max<std::size_t>(1, elementMinBytes(f));
    if (count < 0 || static_cast<uint64_t>(count) > left() / per) {
      throw Error(
          fmt::format("{}: array length {} does not fit the {} bytes of the {} ({}.{} at "
                      "byte {})",
                      channel_, count, bytes_.size(), type_, shape.name, f.name, pos_));
    }
    return static_cast<std::size_t>(count);
  }

  void need(const WireStruct& shape, const WireField& f, std::size_t n) const {
    if (left() < n) {
      throw Error(
          fmt::format("{}: truncated {} ({} bytes): {}.{} needs {} bytes at byte {}, {} "
                      "left",
                      channel_, type_, bytes_.size(), shape.name, f.name, n, pos_, left()));
    }
  }

  void skip(const WireStruct& shape, const WireField& f, std::size_t n) {
    need(shape, f, n);
    pos_ += n;
  }

  // lcm-gen's decoder takes a string's size as its length minus one: a length of 0 throws
  // std::length_error there, INT_MIN reads 2 GB past the buffer.
  void checkString(const WireStruct& shape, const WireField& f) {
    need(shape, f, 4);
    const auto length = static_cast<int32_t>(readBigEndian(bytes_, pos_, 4));
    if (length < 1 || static_cast<std::size_t>(length) > left() - 4) {
      throw Error(
          fmt::format("{}: string length {} at byte {}: expected 1 to {} (the bytes "
                      "left, NUL included) for {}.{}",
                      channel_, length, pos_, left() - 4, shape.name, f.name));
    }
    pos_ += 4 + static_cast<std::size_t>(length);
  }

  std::span<const uint8_t> bytes_;
  std::size_t pos_;
  std::string_view channel_, type_;
};

}  // namespace

void checkWireShape(const WireStruct& shape, std::span<const uint8_t> bytes, std::size_t offset,
                    std::string_view channel, std::string_view type) {
  WireWalk w(bytes, std::min(offset, bytes.size()), channel, type);
  w.walk(shape);
  if (w.pos() != bytes.size()) {
    throw Error(
        fmt::format("{}: {} bytes left over after the {}", channel, bytes.size() - w.pos(), type));
  }
}

}  // namespace swarmbuild
