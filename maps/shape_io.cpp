#include "maps/shape_io.hpp"

#include "maps/builtin_shapes.hpp"
#include "maps/error.hpp"
#include "maps/shape_generators.hpp"
#include "maps/shape_io_common.hpp"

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

using namespace shape_io;  // NOLINT(google-build-using-namespace): maps/' own helpers

namespace {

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
