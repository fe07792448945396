#pragma once

// What the shape-map readers and writers share (maps/shape_io.cpp: the text formats and the
// dispatch; maps/voxel_io.cpp: .vox and .binvox): quoting input for one-line errors, lines and
// blanks, strict integers, and moving a map's cells. Internal to maps/: not a public header.
#include "maps/cell.hpp"
#include "maps/shape_map.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace swarmbuild::shape_io {

/// Largest |coordinate| a text file may give. Far inside int32, so that neighbour arithmetic
/// (c + 1) on any parsed cell cannot overflow.
constexpr int64_t kMaxCoordinate = 1'000'000'000;
/// A piece of input in double quotes for a message: cut after 40 bytes, and bytes that are not
/// printable ASCII written as \xNN, so that binary junk cannot garble a one-line error.
std::string inQuotes(std::string_view text);
/// One character for a message: 'c' when printable, else its byte value.
std::string describeChar(char ch);
/// A blank, tab or carriage return.
bool isBlank(char ch);
std::string_view trimRight(std::string_view s);
/// The 0-based column of the first byte no text file holds (a control character other than
/// tab and carriage return, or a byte outside well-formed UTF-8); nullopt for a line of text.
std::optional<std::size_t> firstBinaryByte(std::string_view line);
/// Throws Error "SOURCE:LINE:COLUMN: unexpected binary data ..." for a line that is not text.
void rejectBinary(std::string_view line, const std::string& source, std::size_t lineNumber,
                  std::string_view extension);
/// The blank-separated words of a line.
std::vector<std::string_view> splitBlanks(std::string_view line);

enum class IntStatus { kOk, kNotInteger, kOutOfRange };
/// A decimal integer with an optional '+' or '-', nothing else (no blanks, no base prefixes,
/// no fraction or exponent), within +-limit. Parsed as int64, so huge inputs never overflow.
IntStatus parseInteger(std::string_view token, int64_t limit, int64_t& value);

/// Moves the cells so that the lowest one lies at z = 0 (x and y are kept).
void dropToGround(std::vector<Cell>& cells);
/// The map moved so that its bounding box starts at (0, 0, 0), for the voxel writers.
std::vector<Cell> shiftedToOrigin(const ShapeMap& map);
/// Extents of the bounding box, in cells (int64: a box may span more than int32 holds).
std::array<int64_t, 3> extentsOf(const ShapeMap& map);

// Calls `onLine(lineNumber, line)` for every line of `text` (1-based numbers, without the
// '\n'; a last line without '\n' counts too).
template <typename OnLine>
void forEachLine(std::string_view text, OnLine&& onLine) {
  std::size_t number = 0;
  while (!text.empty()) {
    const std::size_t end = text.find('\n');
    onLine(++number, text.substr(0, end));
    if (end == std::string_view::npos) break;
    text.remove_prefix(end + 1);
  }
}

}  // namespace swarmbuild::shape_io
