// The binary voxel formats: MagicaVoxel .vox (one model) and binvox, read and written.
#include "maps/error.hpp"
#include "maps/shape_io.hpp"
#include "maps/shape_io_common.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <ostream>
#include <string>
#include <tuple>
#include <unordered_map>
#include <unordered_set>
#include <utility>
#include <vector>

namespace swarmbuild {

using namespace shape_io;  // NOLINT(google-build-using-namespace): maps/' own helpers

namespace {

/// Largest side of a binvox grid, and the most voxels a binvox grid may hold.
constexpr int64_t kMaxBinvoxDim = 4096;
constexpr int64_t kMaxBinvoxVoxels = int64_t{1} << 30;
/// A .vox model is at most 256 voxels along each axis (coordinates are single bytes).
constexpr int64_t kMaxVoxSize = 256;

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

}  // namespace swarmbuild
