#pragma once
// What the shape-map tests share (tests/maps/shape_io_test.cpp, tests/maps/voxel_io_test.cpp):
// a temporary directory, the text of an Error, hand-made .vox and .binvox bytes, small maps.
#include "maps/error.hpp"
#include "maps/shape_io.hpp"

#include "maps/builtin_shapes.hpp"
#include "maps/error.hpp"
#include "tests/support/scratch_dir.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <random>
#include <regex>
#include <sstream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace swarmbuild::shape_io_testing {

namespace fs = std::filesystem;

/// A fresh directory under the system's temporary directory, removed with everything in it.
class TempDir {
 public:
  TempDir() : scratch_("shape_io") {}

  /// Writes `bytes` to the file `name` in this directory and returns its path.
  std::string write(const std::string& name, std::string_view bytes) const {
    const fs::path file = scratch_.path() / name;
    std::ofstream out(file, std::ios::binary);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    EXPECT_TRUE(out.good()) << file;
    return file.string();
  }
  fs::path path() const { return scratch_.path(); }

 private:
  support::ScratchDir scratch_;
};

/// The text of the Error that `f` throws; a test failure if it throws none.
template <typename F>
inline std::string errorOf(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected an Error, none was thrown";
  return {};
}

inline testing::AssertionResult hasText(const std::string& message, std::string_view part) {
  if (message.find(part) != std::string::npos) return testing::AssertionSuccess();
  return testing::AssertionFailure() << "\"" << message << "\" does not contain \"" << part << "\"";
}

inline std::vector<Cell> sorted(std::vector<Cell> cells) {
  std::sort(cells.begin(), cells.end());
  return cells;
}

// --- Hand-made binary files -------------------------------------------------------------

inline std::string le32(uint32_t v) {
  std::string out;
  for (int k = 0; k < 4; ++k) out += static_cast<char>((v >> (8 * k)) & 0xFF);
  return out;
}

inline std::string voxChunk(std::string_view id, const std::string& content,
                            const std::string& children = "") {
  return std::string(id) + le32(static_cast<uint32_t>(content.size())) +
         le32(static_cast<uint32_t>(children.size())) + content + children;
}

inline std::string voxFile(uint32_t version, const std::string& mainChildren) {
  return "VOX " + le32(version) + voxChunk("MAIN", "", mainChildren);
}

inline std::string voxSize(uint32_t x, uint32_t y, uint32_t z) {
  return voxChunk("SIZE", le32(x) + le32(y) + le32(z));
}

inline std::string voxXyzi(const std::vector<std::array<uint8_t, 4>>& voxels) {
  std::string content = le32(static_cast<uint32_t>(voxels.size()));
  for (const auto& v : voxels) {
    for (uint8_t b : v) content += static_cast<char>(b);
  }
  return voxChunk("XYZI", content);
}

// A version-150 file with the chunks MagicaVoxel writes around a model (PACK, RGBA) and a
// scene-graph chunk with a child, which the parser must skip by their sizes.
inline std::string handMadeVox(uint32_t version = 150) {
  return voxFile(version, voxChunk("PACK", le32(1)) + voxSize(3, 4, 5) +
                              voxXyzi({{{0, 0, 2, 1}}, {{2, 3, 2, 7}}, {{1, 1, 4, 9}}}) +
                              voxChunk("RGBA", std::string(1024, '\x7f')) +
                              voxChunk("nTRN", le32(0) + le32(0), voxChunk("NOTE", le32(0))));
}

inline std::string binvoxHeader(std::string_view dims) {
  return "#binvox 1\ndim " + std::string(dims) + "\ntranslate -0.5 -0.5 -0.5\nscale 1\ndata\n";
}

inline std::string runs(const std::vector<std::pair<int, int>>& pairs) {
  std::string out;
  for (const auto& [value, count] : pairs) {
    out += static_cast<char>(value);
    out += static_cast<char>(count);
  }
  return out;
}

// --- A nontrivial admissible shape ------------------------------------------------------

// An L-shaped wall off the origin (negative x) with a chimney and an overhang: a ledge at the
// top of the long wall that only touches the wall through its faces.
inline ShapeMap lShapedWall() {
  std::vector<Cell> cells;
  for (int32_t z = 0; z < 3; ++z) {
    for (int32_t x = -2; x <= 2; ++x) cells.push_back({x, 5, z});  // the long wall
    for (int32_t y = 6; y <= 8; ++y) cells.push_back({-2, y, z});  // the short wall
  }
  cells.push_back({2, 5, 3});                                    // the chimney
  for (int32_t x = -1; x <= 1; ++x) cells.push_back({x, 4, 2});  // the overhang
  return ShapeMap(std::move(cells), "L-wall");
}

inline std::vector<Cell> atOrigin(const ShapeMap& map) {
  std::vector<Cell> cells;
  const Cell lo = toCell(map.bounds().min());
  for (const Cell& c : map.cells()) cells.push_back(c - lo);
  return sorted(cells);
}

// --- shapeFormatForPath -----------------------------------------------------------------

}  // namespace swarmbuild::shape_io_testing
