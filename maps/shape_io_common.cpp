#include "maps/shape_io_common.hpp"

#include "maps/error.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <system_error>

namespace swarmbuild::shape_io {

/// A quoted piece of input in a message is cut after this many bytes.
constexpr std::size_t kMaxQuoted = 40;

// A piece of input in double quotes for a message: cut after kMaxQuoted bytes, and bytes that
// are not printable ASCII written as \xNN, so that binary junk cannot garble a one-line error.
std::string inQuotes(std::string_view text) {
  std::string out = "\"";
  for (char ch : text.substr(0, kMaxQuoted)) {
    const auto byte = static_cast<unsigned char>(ch);
    if (byte >= 0x20 && byte < 0x7f && ch != '"' && ch != '\\') {
      out += ch;
    } else {
      out += fmt::format("\\x{:02X}", byte);
    }
  }
  out += text.size() > kMaxQuoted ? "\"..." : "\"";
  return out;
}

// One character for a message: 'c' when printable, else its byte value.
std::string describeChar(char ch) {
  const auto byte = static_cast<unsigned char>(ch);
  if (byte > 0x20 && byte < 0x7f) return fmt::format("character '{}'", ch);
  if (ch == ' ') return "blank ' '";
  if (ch == '\t') return "tab";
  return fmt::format("byte 0x{:02X}", byte);
}

bool isBlank(char ch) { return ch == ' ' || ch == '\t' || ch == '\r'; }

std::string_view trimRight(std::string_view s) {
  while (!s.empty() && isBlank(s.back())) s.remove_suffix(1);
  return s;
}

// The 0-based column of the first byte no text file holds: a control character other than tab
// and carriage return, or a byte that is not part of well-formed UTF-8 (RFC 3629: no overlong
// forms, no surrogates, nothing above U+10FFFF). nullopt when the line is text.
std::optional<std::size_t> firstBinaryByte(std::string_view line) {
  std::size_t i = 0;
  while (i < line.size()) {
    const auto lead = static_cast<unsigned char>(line[i]);
    if (lead < 0x80) {
      if ((lead < 0x20 && lead != '\t' && lead != '\r') || lead == 0x7f) return i;
      ++i;
      continue;
    }
    // Length of the sequence and the range of its second byte, by lead byte.
    std::size_t length = 0;
    unsigned char lo = 0x80, hi = 0xBF;
    if (lead >= 0xC2 && lead <= 0xDF) {
      length = 2;
    } else if (lead >= 0xE0 && lead <= 0xEF) {
      length = 3;
      if (lead == 0xE0) lo = 0xA0;
      if (lead == 0xED) hi = 0x9F;
    } else if (lead >= 0xF0 && lead <= 0xF4) {
      length = 4;
      if (lead == 0xF0) lo = 0x90;
      if (lead == 0xF4) hi = 0x8F;
    } else {
      return i;
    }
    if (i + length > line.size()) return i;
    for (std::size_t k = 1; k < length; ++k) {
      const auto next = static_cast<unsigned char>(line[i + k]);
      if (next < (k == 1 ? lo : 0x80) || next > (k == 1 ? hi : 0xBF)) return i;
    }
    i += length;
  }
  return std::nullopt;
}

void rejectBinary(std::string_view line, const std::string& source, std::size_t lineNumber,
                  std::string_view extension) {
  if (const auto column = firstBinaryByte(line)) {
    throw Error(
        fmt::format("{}:{}:{}: unexpected binary data (byte 0x{:02X}); is this really "
                    "{} {} file?",
                    source, lineNumber, *column + 1, static_cast<unsigned char>(line[*column]),
                    extension == ".xyz" ? "an" : "a", extension));
  }
}

// The blank-separated words of a line.
std::vector<std::string_view> splitBlanks(std::string_view line) {
  std::vector<std::string_view> words;
  std::size_t i = 0;
  while (true) {
    while (i < line.size() && isBlank(line[i])) ++i;
    if (i == line.size()) return words;
    std::size_t end = i;
    while (end < line.size() && !isBlank(line[end])) ++end;
    words.push_back(line.substr(i, end - i));
    i = end;
  }
}

// A decimal integer with an optional '+' or '-', nothing else (no blanks, no base prefixes, no
// fraction or exponent), within +-limit. Parsed as int64, so huge inputs never overflow.
IntStatus parseInteger(std::string_view token, int64_t limit, int64_t& value) {
  // std::from_chars takes a leading '-' but not '+'.
  const bool plus = !token.empty() && token.front() == '+';
  if (plus) token.remove_prefix(1);
  if (token.empty() || (plus && token.front() == '-')) return IntStatus::kNotInteger;
  const char* end = token.data() + token.size();
  const auto [ptr, ec] = std::from_chars(token.data(), end, value);
  if (ec == std::errc::invalid_argument || ptr != end) return IntStatus::kNotInteger;
  if (ec == std::errc::result_out_of_range || value < -limit || value > limit) {
    return IntStatus::kOutOfRange;
  }
  return IntStatus::kOk;
}

// Moves the cells so that the lowest one lies at z = 0 (x and y are kept).
void dropToGround(std::vector<Cell>& cells) {
  if (cells.empty()) return;
  const int32_t lowest =
      std::min_element(cells.begin(), cells.end(), [](Cell a, Cell b) { return a.z < b.z; })->z;
  for (Cell& c : cells) c.z -= lowest;
}

// The map moved so that its bounding box starts at (0, 0, 0), for the voxel writers.
std::vector<Cell> shiftedToOrigin(const ShapeMap& map) {
  const Cell lo = toCell(map.bounds().min());
  std::vector<Cell> cells;
  cells.reserve(map.size());
  for (const Cell& c : map.cells()) cells.push_back(c - lo);
  return cells;
}

// Extents of the bounding box, in cells (int64: a box may span more than int32 holds).
std::array<int64_t, 3> extentsOf(const ShapeMap& map) {
  const Eigen::Vector3i lo = map.bounds().min();
  const Eigen::Vector3i hi = map.bounds().max();
  std::array<int64_t, 3> extents{};
  for (int a = 0; a < 3; ++a) extents[a] = int64_t{hi[a]} - int64_t{lo[a]} + 1;
  return extents;
}

}  // namespace swarmbuild::shape_io
