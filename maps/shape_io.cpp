#include "maps/shape_io.hpp"

#include "maps/builtin_shapes.hpp"
#include "maps/error.hpp"
#include "maps/shape_generators.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <ostream>
#include <sstream>
#include <system_error>
#include <tuple>
#include <unordered_map>
#include <unordered_set>
#include <utility>
#include <vector>

namespace swarmbuild {
namespace {

/// Largest |coordinate| a text file may give. Far inside int32, so that neighbour arithmetic
/// (c + 1) on any parsed cell cannot overflow.
constexpr int64_t kMaxCoordinate = 1'000'000'000;
/// Largest side of a binvox grid, and the most voxels a binvox grid may hold.
constexpr int64_t kMaxBinvoxDim = 4096;
constexpr int64_t kMaxBinvoxVoxels = int64_t{1} << 30;
/// A .vox model is at most 256 voxels along each axis (coordinates are single bytes).
constexpr int64_t kMaxVoxSize = 256;
/// A quoted piece of input in a message is cut after this many bytes.
constexpr std::size_t kMaxQuoted = 40;

struct Extension {
  std::string_view suffix;
  ShapeFormat format;
};
constexpr std::array<Extension, 6> kExtensions = {{{".xyz", ShapeFormat::kXyz},
                                                   {".txt", ShapeFormat::kXyz},
                                                   {".csv", ShapeFormat::kXyz},
                                                   {".layers", ShapeFormat::kLayers},
                                                   {".vox", ShapeFormat::kVox},
                                                   {".binvox", ShapeFormat::kBinvox}}};

std::string supportedExtensions() {
  std::vector<std::string_view> names;
  for (const Extension& e : kExtensions) names.push_back(e.suffix);
  return fmt::format("{}", fmt::join(names, ", "));
}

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

enum class IntStatus { kOk, kNotInteger, kOutOfRange };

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

// A coordinate for the text formats; `where` is "SOURCE:LINE".
int32_t parseCoordinate(std::string_view token, const std::string& where) {
  int64_t value = 0;
  switch (parseInteger(token, kMaxCoordinate, value)) {
    case IntStatus::kOk:
      return static_cast<int32_t>(value);
    case IntStatus::kNotInteger:
      throw Error(
          fmt::format("{}: {} is not an integer (expected decimal digits with an "
                      "optional sign)",
                      where, inQuotes(token)));
    case IntStatus::kOutOfRange:
      break;
  }
  throw Error(fmt::format("{}: {} is out of range (coordinates must be within +-{})", where,
                          inQuotes(token), kMaxCoordinate));
}

// The integers of an .xyz line (comment removed): separated by blanks and/or one comma.
std::vector<std::string_view> splitXyzFields(std::string_view data, const std::string& where) {
  std::vector<std::string_view> fields;
  bool commaPending = false;  // A comma since the last field: the next one must be a value.
  std::size_t i = 0;
  while (i < data.size()) {
    if (isBlank(data[i])) {
      ++i;
    } else if (data[i] == ',') {
      // Two commas in a row, or one at an end, mean a missing value in a CSV row.
      if (fields.empty() || commaPending) {
        throw Error(
            fmt::format("{}: empty value before ',' (expected 3 integers \"x y z\")", where));
      }
      commaPending = true;
      ++i;
    } else {
      std::size_t end = i;
      while (end < data.size() && !isBlank(data[end]) && data[end] != ',') ++end;
      fields.push_back(data.substr(i, end - i));
      commaPending = false;
      i = end;
    }
  }
  if (commaPending) {
    throw Error(
        fmt::format("{}: empty value after the last ',' (expected 3 integers \"x y z\")", where));
  }
  return fields;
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

/// Bounds-checked little-endian reads over a byte string. Offsets in messages are from the
/// start of the file; a sub-reader covers one chunk and refuses to read past its end.
class ByteReader {
 public:
  ByteReader(std::string_view bytes, const std::string& source, std::size_t base,
             std::string context)
      : bytes_(bytes), source_(source), base_(base), context_(std::move(context)) {}

  std::size_t offset() const { return base_ + pos_; }
  bool atEnd() const { return pos_ == bytes_.size(); }
  std::size_t remaining() const { return bytes_.size() - pos_; }

  [[noreturn]] void fail(std::size_t at, std::string_view what) const {
    throw Error(fmt::format("{}: byte {}: {}", source_, at, what));
  }

  std::string_view take(std::size_t n, std::string_view what) {
    if (n > remaining()) {
      fail(offset(), fmt::format("expected {} ({} bytes), but {} ends at byte {}", what, n,
                                 context_, base_ + bytes_.size()));
    }
    const std::string_view out = bytes_.substr(pos_, n);
    pos_ += n;
    return out;
  }

  int32_t i32(std::string_view what) {
    const std::string_view b = take(4, what);
    uint32_t v = 0;
    for (int k = 3; k >= 0; --k) v = (v << 8) | static_cast<unsigned char>(b[k]);
    return static_cast<int32_t>(v);
  }

  /// A reader over the next n bytes (which this one skips).
  ByteReader sub(std::size_t n, std::string_view what, std::string context) {
    const std::size_t start = offset();
    return ByteReader(take(n, what), source_, start, std::move(context));
  }

 private:
  std::string_view bytes_;
  const std::string& source_;
  std::size_t base_;
  std::string context_;
  std::size_t pos_ = 0;
};

// A chunk size field (int32, must not be negative).
std::size_t readChunkSize(ByteReader& in, std::string_view what) {
  const std::size_t at = in.offset();
  const int32_t size = in.i32(what);
  if (size < 0) in.fail(at, fmt::format("{} is {} (expected a size >= 0)", what, size));
  return static_cast<std::size_t>(size);
}

void appendU32(std::string& out, uint32_t v) {
  for (int k = 0; k < 4; ++k) out += static_cast<char>((v >> (8 * k)) & 0xFF);
}

void appendChunkHeader(std::string& out, std::string_view id, std::size_t content,
                       std::size_t children) {
  out += id;
  appendU32(out, static_cast<uint32_t>(content));
  appendU32(out, static_cast<uint32_t>(children));
}

// The binvox grid shape: the "dim" line's three numbers. The linear voxel index is
// x * (n1 * n2) + z * n2 + y (binvox's "y runs fastest, then z, then x"), so n0 is the extent
// along binvox x, n1 along binvox z and n2 along binvox y (up).
struct BinvoxDims {
  int64_t n0 = 0;
  int64_t n1 = 0;
  int64_t n2 = 0;
  int64_t total() const { return n0 * n1 * n2; }
};

BinvoxDims parseBinvoxDims(const std::vector<std::string_view>& words, const std::string& where) {
  if (words.size() != 4) {
    throw Error(fmt::format("{}: expected \"dim D W H\" with 3 numbers, found {}", where,
                            words.size() - 1));
  }
  std::array<int64_t, 3> n{};
  for (std::size_t a = 0; a < 3; ++a) {
    if (parseInteger(words[a + 1], kMaxBinvoxDim, n[a]) != IntStatus::kOk || n[a] < 1) {
      throw Error(fmt::format("{}: bad dim {} (expected an integer from 1 to {})", where,
                              inQuotes(words[a + 1]), kMaxBinvoxDim));
    }
  }
  const BinvoxDims dims{n[0], n[1], n[2]};
  if (dims.total() > kMaxBinvoxVoxels) {
    throw Error(fmt::format("{}: the grid {} x {} x {} holds {} voxels; at most {} are supported",
                            where, n[0], n[1], n[2], dims.total(), kMaxBinvoxVoxels));
  }
  return dims;
}

}  // namespace

ShapeFormat shapeFormatForPath(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  if (ext.empty()) {
    throw Error(fmt::format("{}: the file name has no extension; supported: {}", path,
                            supportedExtensions()));
  }
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
  for (const Extension& e : kExtensions) {
    if (ext == e.suffix) return e.format;
  }
  throw Error(fmt::format("{}: unknown shape-map extension {}; supported: {}", path,
                          inQuotes(std::filesystem::path(path).extension().string()),
                          supportedExtensions()));
}

ShapeMap parseXyz(std::string_view text, const std::string& source) {
  std::vector<Cell> cells;
  std::unordered_map<Cell, std::size_t, CellHash> lineOf;
  forEachLine(text, [&](std::size_t number, std::string_view line) {
    rejectBinary(line, source, number, ".xyz");
    const std::string where = fmt::format("{}:{}", source, number);
    const std::vector<std::string_view> fields =
        splitXyzFields(line.substr(0, line.find('#')), where);
    if (fields.empty()) return;  // Blank or comment-only.
    if (fields.size() != 3) {
      throw Error(fmt::format("{}: expected 3 integers \"x y z\", found {}", where, fields.size()));
    }
    const Cell c{parseCoordinate(fields[0], where), parseCoordinate(fields[1], where),
                 parseCoordinate(fields[2], where)};
    const auto [it, inserted] = lineOf.try_emplace(c, number);
    if (!inserted) {
      throw Error(
          fmt::format("{}: cube {} is already listed on line {}", where, toString(c), it->second));
    }
    cells.push_back(c);
  });
  return ShapeMap(std::move(cells), source);
}

ShapeMap parseLayers(std::string_view text, const std::string& source) {
  std::vector<Cell> cells;
  std::unordered_map<int64_t, std::size_t> layerLine;  // layer z -> line of its header
  std::optional<int32_t> z;                            // The current layer, once one started.
  int64_t row = 0;
  int64_t originX = 0, originY = 0;
  std::optional<std::size_t> originLine;

  // The `count` integers after a keyword line's first word; `expected` describes the line.
  auto integers = [](const std::vector<std::string_view>& words, std::size_t count,
                     std::string_view line, const std::string& where, std::string_view expected) {
    std::vector<int64_t> values;
    if (words.size() == count + 1) {
      for (std::size_t k = 1; k <= count; ++k) {
        int64_t v = 0;
        if (parseInteger(words[k], kMaxCoordinate, v) != IntStatus::kOk) break;
        values.push_back(v);
      }
    }
    if (values.size() != count) {
      throw Error(fmt::format("{}: expected {}, found {}", where, expected, inQuotes(line)));
    }
    return values;
  };

  forEachLine(text, [&](std::size_t number, std::string_view raw) {
    rejectBinary(raw, source, number, ".layers");
    const std::string_view line = trimRight(raw);
    if (line.empty() || line.front() == ';') return;
    const std::string where = fmt::format("{}:{}", source, number);
    const std::vector<std::string_view> words = splitBlanks(line);
    if (words.front() == "layer") {
      const std::vector<int64_t> v =
          integers(words, 1, line, where, "\"layer Z\" with Z an integer from 0 to 1000000000");
      if (v[0] < 0) {
        throw Error(
            fmt::format("{}: layer {} is below the ground; layers start at z = 0", where, v[0]));
      }
      const auto [it, inserted] = layerLine.try_emplace(v[0], number);
      if (!inserted) {
        throw Error(
            fmt::format("{}: layer {} is already given on line {}", where, v[0], it->second));
      }
      z = static_cast<int32_t>(v[0]);
      row = 0;
      return;
    }
    if (words.front() == "origin") {
      // The origin applies to every layer, so it must come first and only once.
      if (originLine) {
        throw Error(fmt::format("{}: the origin is already given on line {}", where, *originLine));
      }
      if (z) throw Error(fmt::format("{}: \"origin X Y\" must come before the first layer", where));
      const std::vector<int64_t> v =
          integers(words, 2, line, where, "\"origin X Y\" with X and Y integers");
      originX = v[0];
      originY = v[1];
      originLine = number;
      return;
    }
    if (!z) {
      throw Error(
          fmt::format("{}: a row before any \"layer Z\" line (found {})", where, inQuotes(line)));
    }
    const int64_t y = originY + row;
    for (std::size_t column = 0; column < line.size(); ++column) {
      const char ch = line[column];
      if (ch == '.') continue;
      if (ch != '#') {
        throw Error(fmt::format("{}:{}: unexpected {} in a row (expected '#' or '.')", where,
                                column + 1, describeChar(ch)));
      }
      const int64_t x = originX + static_cast<int64_t>(column);
      if (std::max(std::abs(x), std::abs(y)) > kMaxCoordinate) {
        throw Error(
            fmt::format("{}:{}: the cube at x = {}, y = {} is out of range (coordinates "
                        "must be within +-{})",
                        where, column + 1, x, y, kMaxCoordinate));
      }
      cells.push_back({static_cast<int32_t>(x), static_cast<int32_t>(y), *z});
    }
    ++row;
  });
  return ShapeMap(std::move(cells), source);
}

ShapeMap parseVox(std::string_view bytes, const std::string& source) {
  ByteReader file(bytes, source, 0, "the file");
  if (bytes.substr(0, 4) != "VOX ") {
    file.fail(0, fmt::format("expected the magic \"VOX \" of a MagicaVoxel file, found {}; is "
                             "this really a .vox file?",
                             inQuotes(bytes.substr(0, 4))));
  }
  file.take(4, "the magic \"VOX \"");
  const std::size_t versionAt = file.offset();
  const int32_t version = file.i32("the version (int32)");
  if (version != 150 && version != 200) {
    file.fail(versionAt, fmt::format("unsupported .vox version {} (expected 150 or 200)", version));
  }

  const std::size_t mainAt = file.offset();
  const std::string_view mainId = file.take(4, "the chunk id \"MAIN\"");
  if (mainId != "MAIN") {
    file.fail(mainAt, fmt::format("expected the chunk \"MAIN\", found {}", inQuotes(mainId)));
  }
  const std::size_t mainContent = readChunkSize(file, "the MAIN chunk's content size");
  const std::size_t mainChildren = readChunkSize(file, "the MAIN chunk's children size");
  file.take(mainContent, "the MAIN chunk's content");
  ByteReader children = file.sub(mainChildren, "the MAIN chunk's children", "the MAIN chunk");
  if (!file.atEnd()) {
    file.fail(file.offset(), fmt::format("{} unexpected bytes after the MAIN chunk (expected the "
                                         "end of the file)",
                                         file.remaining()));
  }

  std::optional<std::array<int32_t, 3>> size;  // The latest SIZE chunk.
  int models = 0;                              // XYZI chunks seen.
  std::vector<Cell> cells;
  while (!children.atEnd()) {
    const std::size_t chunkAt = children.offset();
    const std::string_view id = children.take(4, "a chunk id");
    const std::string name = inQuotes(id);
    const std::size_t contentSize =
        readChunkSize(children, fmt::format("the {} chunk's content size", name));
    const std::size_t childrenSize =
        readChunkSize(children, fmt::format("the {} chunk's children size", name));
    ByteReader content = children.sub(contentSize, fmt::format("the {} chunk's content", name),
                                      fmt::format("the {} chunk", name));
    // Chunks nest only in scene-graph data we do not read: skip their children whole.
    children.take(childrenSize, fmt::format("the {} chunk's children", name));

    if (id == "SIZE") {
      std::array<int32_t, 3> s{};
      for (int a = 0; a < 3; ++a) {
        const std::size_t at = content.offset();
        s[a] = content.i32(fmt::format("the model size along {} (int32)", "xyz"[a]));
        if (s[a] < 1 || s[a] > kMaxVoxSize) {
          content.fail(at, fmt::format("the model size along {} is {} (expected 1 to {})", "xyz"[a],
                                       s[a], kMaxVoxSize));
        }
      }
      size = s;
    } else if (id == "XYZI") {
      if (!size) content.fail(chunkAt, "an XYZI chunk before any SIZE chunk (expected SIZE first)");
      if (++models > 1) continue;  // Counted for the message below; not read.
      const std::size_t countAt = content.offset();
      const int32_t count = content.i32("the voxel count (int32)");
      if (count < 0) {
        content.fail(countAt, fmt::format("the voxel count is {} (expected >= 0)", count));
      }
      std::unordered_set<Cell, CellHash> seen;
      for (int32_t k = 0; k < count; ++k) {
        const std::size_t at = content.offset();
        const std::string_view v =
            content.take(4, fmt::format("voxel {} of {} (x, y, z, color)", k + 1, count));
        const Cell c{static_cast<unsigned char>(v[0]), static_cast<unsigned char>(v[1]),
                     static_cast<unsigned char>(v[2])};
        if (c.x >= (*size)[0] || c.y >= (*size)[1] || c.z >= (*size)[2]) {
          content.fail(at, fmt::format("voxel {} lies outside the model's SIZE {} x {} x {}",
                                       toString(c), (*size)[0], (*size)[1], (*size)[2]));
        }
        if (!seen.insert(c).second) {
          content.fail(at, fmt::format("voxel {} is listed twice", toString(c)));
        }
        cells.push_back(c);
      }
    }
    // Anything else (PACK, RGBA, MATL, nTRN, nGRP, nSHP, LAYR, rOBJ, rCAM, NOTE, IMAP, ...)
    // carries palette, material or scene data that a shape map does not need.
  }
  if (models == 0) {
    throw Error(fmt::format("{}: no XYZI chunk: the file holds no model (expected one)", source));
  }
  if (models > 1) {
    throw Error(
        fmt::format("{}: the file holds {} models; multiple models are not supported "
                    "(merge them into one model)",
                    source, models));
  }
  if (cells.empty()) throw Error(fmt::format("{}: no voxels: the model is empty", source));
  dropToGround(cells);
  return ShapeMap(std::move(cells), source);
}

ShapeMap parseBinvox(std::string_view bytes, const std::string& source) {
  // The header: text lines up to and including "data".
  std::size_t pos = 0;
  std::size_t lineNumber = 0;
  std::optional<BinvoxDims> dims;
  bool sawData = false;
  while (!sawData) {
    // An empty file reads as an empty first line, which the header check refuses.
    if (pos == bytes.size() && lineNumber > 0) {
      throw Error(
          fmt::format("{}:{}: the header ends without a \"data\" line", source, lineNumber));
    }
    const std::size_t end = bytes.find('\n', pos);
    const std::string_view raw =
        bytes.substr(pos, end == std::string_view::npos ? std::string_view::npos : end - pos);
    pos = end == std::string_view::npos ? bytes.size() : end + 1;
    ++lineNumber;
    const std::string where = fmt::format("{}:{}", source, lineNumber);
    const std::string_view line = trimRight(raw);
    if (lineNumber == 1) {
      if (line != "#binvox 1") {
        throw Error(
            fmt::format("{}: expected the header \"#binvox 1\", found {}; is this really "
                        "a .binvox file?",
                        where, inQuotes(line)));
      }
      continue;
    }
    const std::vector<std::string_view> words = splitBlanks(line);
    if (words.empty()) {
      throw Error(
          fmt::format("{}: an empty header line (expected dim, translate, scale or data)", where));
    }
    if (words.front() == "dim") {
      if (dims) throw Error(fmt::format("{}: a second \"dim\" line", where));
      dims = parseBinvoxDims(words, where);
    } else if (words.front() == "data") {
      if (words.size() != 1) {
        throw Error(fmt::format("{}: expected \"data\" alone on its line", where));
      }
      if (!dims) throw Error(fmt::format("{}: \"data\" before any \"dim D W H\" line", where));
      sawData = true;
    } else if (words.front() != "translate" && words.front() != "scale") {
      // translate and scale place the grid in model space; a shape map does not need them.
      throw Error(
          fmt::format("{}: unexpected header line {} (expected dim, translate, scale or "
                      "data)",
                      where, inQuotes(line)));
    }
  }

  // The data: (value, count) byte pairs covering the grid exactly.
  const int64_t total = dims->total();
  const int64_t slab = dims->n1 * dims->n2;
  int64_t index = 0;
  std::vector<Cell> cells;
  for (; pos < bytes.size(); pos += 2) {
    if (index == total) {
      throw Error(fmt::format("{}: byte {}: {} unexpected bytes after the last of the {} voxels",
                              source, pos, bytes.size() - pos, total));
    }
    if (pos + 1 == bytes.size()) {
      throw Error(
          fmt::format("{}: byte {}: a value byte without its count byte at the end (the "
                      "data must be pairs of bytes)",
                      source, pos));
    }
    const auto value = static_cast<unsigned char>(bytes[pos]);
    const auto count = static_cast<unsigned char>(bytes[pos + 1]);
    if (value > 1) {
      throw Error(fmt::format("{}: byte {}: voxel value {} (expected 0 or 1)", source, pos, value));
    }
    if (count == 0) {
      throw Error(fmt::format("{}: byte {}: run length 0 (expected 1 to 255)", source, pos + 1));
    }
    if (index + count > total) {
      throw Error(
          fmt::format("{}: byte {}: a run of {} voxels overflows the grid: only {} of its "
                      "{} voxels remain",
                      source, pos, count, total - index, total));
    }
    if (value == 1) {
      // More filled voxels than kMaxBoxCells cannot fit an admissible box: refuse before
      // allocating for them.
      if (static_cast<int64_t>(cells.size()) + count > kMaxBoxCells) {
        throw Error(
            fmt::format("{}: byte {}: more than {} filled voxels; at most {} are "
                        "supported",
                        source, pos, kMaxBoxCells, kMaxBoxCells));
      }
      for (int64_t i = index; i < index + count; ++i) {
        const int64_t bx = i / slab;
        const int64_t bz = (i / dims->n2) % dims->n1;
        const int64_t by = i % dims->n2;
        // binvox is y-up; a quarter turn about x makes it z-up and keeps the handedness.
        cells.push_back({static_cast<int32_t>(bx), static_cast<int32_t>(dims->n1 - 1 - bz),
                         static_cast<int32_t>(by)});
      }
    }
    index += count;
  }
  if (index < total) {
    throw Error(
        fmt::format("{}: byte {}: the data ends after {} of the {} voxels (expected more "
                    "runs)",
                    source, bytes.size(), index, total));
  }
  if (cells.empty()) throw Error(fmt::format("{}: no voxels: the grid is empty", source));
  dropToGround(cells);
  return ShapeMap(std::move(cells), source);
}

void writeXyz(const ShapeMap& map, std::ostream& out) {
  out << fmt::format("# swarmbuild shape map: {} cubes, one \"x y z\" per line\n", map.size());
  for (const Cell& c : map.cells()) out << fmt::format("{} {} {}\n", c.x, c.y, c.z);
}

void writeLayers(const ShapeMap& map, std::ostream& out) {
  out << fmt::format("; swarmbuild shape map: {} cubes; '#' is a cube, '.' empty\n", map.size());
  if (map.empty()) return;
  const Eigen::Vector3i lo = map.bounds().min();
  const Eigen::Vector3i hi = map.bounds().max();
  if (lo.z() < 0) {
    throw Error(
        fmt::format("{}: cannot write .layers: the map reaches z = {}, and layers start "
                    "at z = 0",
                    map.source(), lo.z()));
  }
  // Layer by layer, row by row: the order in which the rows are written.
  std::vector<Cell> cells = map.cells();
  std::sort(cells.begin(), cells.end(),
            [](Cell a, Cell b) { return std::tie(a.z, a.y, a.x) < std::tie(b.z, b.y, b.x); });
  int64_t layerCount = 0;
  for (std::size_t i = 0; i < cells.size(); ++i) {
    if (i == 0 || cells[i].z != cells[i - 1].z) ++layerCount;
  }
  // Every layer is written as the full x-y rectangle, so refuse boxes that would not fit
  // (divisions, not products: the extents of an arbitrary map can overflow int64 when
  // multiplied).
  const std::array<int64_t, 3> extents = extentsOf(map);
  if (extents[0] > kMaxBoxCells / extents[1] / layerCount) {
    throw Error(fmt::format("{}: cannot write .layers: {} layers of {} x {} cells exceed {} cells",
                            map.source(), layerCount, extents[0], extents[1], kMaxBoxCells));
  }
  if (lo.x() != 0 || lo.y() != 0) out << fmt::format("origin {} {}\n", lo.x(), lo.y());
  const auto width = static_cast<std::size_t>(extents[0]);
  for (auto it = cells.begin(); it != cells.end();) {
    const int32_t z = it->z;
    out << fmt::format("layer {}\n", z);
    for (int64_t y = lo.y(); y <= hi.y(); ++y) {
      std::string row(width, '.');
      for (; it != cells.end() && it->z == z && it->y == y; ++it) {
        row[static_cast<std::size_t>(int64_t{it->x} - lo.x())] = '#';
      }
      out << row << '\n';
    }
  }
}

void writeVox(const ShapeMap& map, std::ostream& out) {
  if (map.empty()) {
    throw Error(fmt::format("{}: cannot write .vox: the map has no cubes", map.source()));
  }
  const std::array<int64_t, 3> extents = extentsOf(map);
  for (int a = 0; a < 3; ++a) {
    if (extents[a] > kMaxVoxSize) {
      throw Error(
          fmt::format("{}: cannot write .vox: the map spans {} cells along {}; a .vox "
                      "model holds at most {}",
                      map.source(), extents[a], "xyz"[a], kMaxVoxSize));
    }
  }
  const std::vector<Cell> cells = shiftedToOrigin(map);
  constexpr std::size_t kHeader = 12;  // id, content size, children size
  const std::size_t sizeChunk = kHeader + 12;
  const std::size_t xyziChunk = kHeader + 4 + 4 * cells.size();

  std::string bytes = "VOX ";
  appendU32(bytes, 150);
  appendChunkHeader(bytes, "MAIN", 0, sizeChunk + xyziChunk);
  appendChunkHeader(bytes, "SIZE", 12, 0);
  for (int64_t e : extents) appendU32(bytes, static_cast<uint32_t>(e));
  appendChunkHeader(bytes, "XYZI", 4 + 4 * cells.size(), 0);
  appendU32(bytes, static_cast<uint32_t>(cells.size()));
  for (const Cell& c : cells) {
    // Color index 1: the first entry of the default palette (0 means "no voxel").
    for (int32_t v : {c.x, c.y, c.z, 1}) bytes += static_cast<char>(v);
  }
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

void writeBinvox(const ShapeMap& map, std::ostream& out) {
  if (map.empty()) {
    throw Error(fmt::format("{}: cannot write .binvox: the map has no cubes", map.source()));
  }
  const std::array<int64_t, 3> extents = extentsOf(map);
  const int64_t dim = *std::max_element(extents.begin(), extents.end());
  if (dim > kMaxBinvoxDim || dim * dim * dim > kMaxBinvoxVoxels) {
    throw Error(fmt::format("{}: cannot write .binvox: a cube grid of side {} exceeds {} voxels",
                            map.source(), dim, kMaxBinvoxVoxels));
  }
  // The inverse of the parser's axis mapping: binvox (x, y, z) = (x, z, dim - 1 - y).
  std::vector<int64_t> filled;
  filled.reserve(map.size());
  for (const Cell& c : shiftedToOrigin(map)) {
    filled.push_back(int64_t{c.x} * dim * dim + (dim - 1 - c.y) * dim + c.z);
  }
  std::sort(filled.begin(), filled.end());

  std::string bytes =
      fmt::format("#binvox 1\ndim {0} {0} {0}\ntranslate 0 0 0\nscale {0}\ndata\n", dim);
  auto run = [&bytes](char value, int64_t length) {
    for (; length > 0; length -= 255) {
      bytes += value;
      bytes += static_cast<char>(std::min<int64_t>(length, 255));
    }
  };
  int64_t next = 0;  // The first voxel index not yet written.
  for (std::size_t i = 0; i < filled.size();) {
    std::size_t j = i + 1;
    while (j < filled.size() && filled[j] == filled[j - 1] + 1) ++j;
    run(0, filled[i] - next);
    run(1, static_cast<int64_t>(j - i));
    next = filled[j - 1] + 1;
    i = j;
  }
  run(0, dim * dim * dim - next);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

ShapeMap readShapeFile(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw Error(fmt::format("{}: cannot open the file (it is a directory)", path));
  }
  errno = 0;
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    // libstdc++ opens through fopen, which sets errno; fall back for other libraries.
    const std::string reason =
        errno != 0 ? std::generic_category().message(errno) : std::string("cannot read it");
    throw Error(fmt::format("{}: cannot open the file ({})", path, reason));
  }
  // Before reading: an unknown extension needs no I/O to be refused.
  const ShapeFormat format = shapeFormatForPath(path);
  std::ostringstream content;
  content << in.rdbuf();
  if (in.bad()) throw Error(fmt::format("{}: cannot read the file (read error)", path));
  const std::string bytes = std::move(content).str();

  ShapeMap map;
  switch (format) {
    case ShapeFormat::kXyz:
      map = parseXyz(bytes, path);
      break;
    case ShapeFormat::kLayers:
      map = parseLayers(bytes, path);
      break;
    case ShapeFormat::kVox:
      map = parseVox(bytes, path);
      break;
    case ShapeFormat::kBinvox:
      map = parseBinvox(bytes, path);
      break;
  }
  validateAdmissible(map);
  return map;
}

ShapeMap loadShape(const std::string& mapOrName) {
  std::error_code ec;
  // A regular file wins; a directory that happens to have a built-in's name does not.
  if (std::filesystem::is_regular_file(mapOrName, ec)) return readShapeFile(mapOrName);
  if (const BuiltinShape* shape = findBuiltinShape(mapOrName)) return loadBuiltinShape(*shape);
  if (std::optional<ShapeMap> generated = generateShape(mapOrName)) {
    validateAdmissible(*generated);
    return std::move(*generated);
  }
  if (std::filesystem::exists(mapOrName, ec)) return readShapeFile(mapOrName);
  std::vector<std::string_view> names;
  for (const BuiltinShape& s : builtinShapes()) names.push_back(s.name);
  throw Error(
      fmt::format("{}: no such file, and not a built-in shape (built-ins: {}; "
                  "generated: pyramid:BASE, sponge:LEVEL)",
                  mapOrName, fmt::join(names, ", ")));
}

}  // namespace swarmbuild
