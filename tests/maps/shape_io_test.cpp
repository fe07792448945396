#include "maps/shape_io.hpp"

#include "maps/builtin_shapes.hpp"
#include "maps/error.hpp"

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

namespace swarmbuild {
namespace {

namespace fs = std::filesystem;

/// A fresh directory under the system's temporary directory, removed with everything in it.
class TempDir {
 public:
  TempDir() {
    std::random_device random;
    const std::string test = testing::UnitTest::GetInstance()->current_test_info()->name();
    // create_directory is false when the name is taken: draw again.
    do {
      path_ = fs::temp_directory_path() /
              ("swarmbuild_shape_io_" + test + "_" + std::to_string(random()));
    } while (!fs::create_directory(path_));
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  /// Writes `bytes` to the file `name` in this directory and returns its path.
  std::string write(const std::string& name, std::string_view bytes) const {
    const fs::path file = path_ / name;
    std::ofstream out(file, std::ios::binary);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    EXPECT_TRUE(out.good()) << file;
    return file.string();
  }
  fs::path path() const { return path_; }

 private:
  fs::path path_;
};

/// The text of the Error that `f` throws; a test failure if it throws none.
template <typename F>
std::string errorOf(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected an Error, none was thrown";
  return {};
}

testing::AssertionResult hasText(const std::string& message, std::string_view part) {
  if (message.find(part) != std::string::npos) return testing::AssertionSuccess();
  return testing::AssertionFailure() << "\"" << message << "\" does not contain \"" << part << "\"";
}

std::vector<Cell> sorted(std::vector<Cell> cells) {
  std::sort(cells.begin(), cells.end());
  return cells;
}

// --- Hand-made binary files -------------------------------------------------------------

std::string le32(uint32_t v) {
  std::string out;
  for (int k = 0; k < 4; ++k) out += static_cast<char>((v >> (8 * k)) & 0xFF);
  return out;
}

std::string voxChunk(std::string_view id, const std::string& content,
                     const std::string& children = "") {
  return std::string(id) + le32(static_cast<uint32_t>(content.size())) +
         le32(static_cast<uint32_t>(children.size())) + content + children;
}

std::string voxFile(uint32_t version, const std::string& mainChildren) {
  return "VOX " + le32(version) + voxChunk("MAIN", "", mainChildren);
}

std::string voxSize(uint32_t x, uint32_t y, uint32_t z) {
  return voxChunk("SIZE", le32(x) + le32(y) + le32(z));
}

std::string voxXyzi(const std::vector<std::array<uint8_t, 4>>& voxels) {
  std::string content = le32(static_cast<uint32_t>(voxels.size()));
  for (const auto& v : voxels) {
    for (uint8_t b : v) content += static_cast<char>(b);
  }
  return voxChunk("XYZI", content);
}

// A version-150 file with the chunks MagicaVoxel writes around a model (PACK, RGBA) and a
// scene-graph chunk with a child, which the parser must skip by their sizes.
std::string handMadeVox(uint32_t version = 150) {
  return voxFile(version, voxChunk("PACK", le32(1)) + voxSize(3, 4, 5) +
                              voxXyzi({{{0, 0, 2, 1}}, {{2, 3, 2, 7}}, {{1, 1, 4, 9}}}) +
                              voxChunk("RGBA", std::string(1024, '\x7f')) +
                              voxChunk("nTRN", le32(0) + le32(0), voxChunk("NOTE", le32(0))));
}

std::string binvoxHeader(std::string_view dims) {
  return "#binvox 1\ndim " + std::string(dims) + "\ntranslate -0.5 -0.5 -0.5\nscale 1\ndata\n";
}

std::string runs(const std::vector<std::pair<int, int>>& pairs) {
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
ShapeMap lShapedWall() {
  std::vector<Cell> cells;
  for (int32_t z = 0; z < 3; ++z) {
    for (int32_t x = -2; x <= 2; ++x) cells.push_back({x, 5, z});  // the long wall
    for (int32_t y = 6; y <= 8; ++y) cells.push_back({-2, y, z});  // the short wall
  }
  cells.push_back({2, 5, 3});                                    // the chimney
  for (int32_t x = -1; x <= 1; ++x) cells.push_back({x, 4, 2});  // the overhang
  return ShapeMap(std::move(cells), "L-wall");
}

std::vector<Cell> atOrigin(const ShapeMap& map) {
  std::vector<Cell> cells;
  const Cell lo = toCell(map.bounds().min());
  for (const Cell& c : map.cells()) cells.push_back(c - lo);
  return sorted(cells);
}

// --- shapeFormatForPath -----------------------------------------------------------------

TEST(ShapeFormatForPath, PicksTheFormatByExtensionIgnoringCase) {
  EXPECT_EQ(shapeFormatForPath("a/b.xyz"), ShapeFormat::kXyz);
  EXPECT_EQ(shapeFormatForPath("b.TXT"), ShapeFormat::kXyz);
  EXPECT_EQ(shapeFormatForPath("b.Csv"), ShapeFormat::kXyz);
  EXPECT_EQ(shapeFormatForPath("tower.layers"), ShapeFormat::kLayers);
  EXPECT_EQ(shapeFormatForPath("x.y/tower.VOX"), ShapeFormat::kVox);
  EXPECT_EQ(shapeFormatForPath("chair.BinVox"), ShapeFormat::kBinvox);
}

TEST(ShapeFormatForPath, UnknownOrMissingExtensionListsTheSupportedOnes) {
  const std::string unknown = errorOf([] { shapeFormatForPath("model.obj"); });
  EXPECT_TRUE(hasText(unknown, "model.obj: unknown shape-map extension \".obj\""));
  EXPECT_TRUE(hasText(unknown, ".xyz, .txt, .csv, .layers, .vox, .binvox"));
  const std::string missing = errorOf([] { shapeFormatForPath("dir.d/model"); });
  EXPECT_TRUE(hasText(missing, "dir.d/model: the file name has no extension"));
  EXPECT_TRUE(hasText(missing, ".binvox"));
}

// --- .xyz -------------------------------------------------------------------------------

TEST(ParseXyz, ReadsBlankAndCommaSeparatedLinesWithComments) {
  const ShapeMap dut = parseXyz(
      "# description: a test\n"
      "\n"
      "1 2 3\n"
      "4,5,6   # trailing comment\n"
      "  -7, +8 ,\t9\r\n"
      "   \t\n"
      "# 10 11 12\n"
      "0 0 0",  // no final newline
      "t.xyz");
  EXPECT_EQ(dut.source(), "t.xyz");
  EXPECT_EQ(dut.cells(), sorted({{1, 2, 3}, {4, 5, 6}, {-7, 8, 9}, {0, 0, 0}}));
}

TEST(ParseXyz, AcceptsTheCoordinateLimits) {
  const ShapeMap dut = parseXyz("-1000000000 1000000000 +1000000000\n", "t.xyz");
  EXPECT_EQ(dut.cells(), (std::vector<Cell>{{-1000000000, 1000000000, 1000000000}}));
}

TEST(ParseXyz, EmptyTextIsAnEmptyMap) {
  EXPECT_TRUE(parseXyz("", "t.xyz").empty());
  EXPECT_TRUE(parseXyz("# only a comment\n\n", "t.xyz").empty());
}

TEST(ParseXyz, CountsTheNumbersOnALine) {
  EXPECT_TRUE(hasText(errorOf([] { parseXyz("0 0 0\n1 2\n", "hand.xyz"); }),
                      "hand.xyz:2: expected 3 integers \"x y z\", found 2"));
  EXPECT_TRUE(hasText(errorOf([] { parseXyz("1 2 3 4\n", "hand.xyz"); }),
                      "hand.xyz:1: expected 3 integers \"x y z\", found 4"));
  EXPECT_TRUE(hasText(errorOf([] { parseXyz("7 # 8 9\n", "hand.xyz"); }),
                      "hand.xyz:1: expected 3 integers \"x y z\", found 1"));
}

TEST(ParseXyz, RejectsEverythingButDecimalIntegers) {
  for (const std::string token : {"1.5", "1e3", "abc", "0x10", "--1", "+-1", "-", "+", "1-"}) {
    const std::string text = "0 0 0\n1 " + token + " 3\n";
    EXPECT_TRUE(hasText(errorOf([&] { parseXyz(text, "hand.xyz"); }),
                        "hand.xyz:2: \"" + token + "\" is not an integer"));
  }
}

TEST(ParseXyz, RejectsEmptyCommaFields) {
  for (const std::string line : {"1,,2,3", ",1,2,3", "1,2,3,"}) {
    EXPECT_TRUE(hasText(errorOf([&] { parseXyz(line, "t.csv"); }), "t.csv:1: empty value")) << line;
  }
}

TEST(ParseXyz, RefusesCoordinatesOutOfRangeWithoutOverflow) {
  for (const std::string token :
       {"1000000001", "-1000000001", "2147483648", "99999999999999999999999999"}) {
    EXPECT_TRUE(hasText(errorOf([&] { parseXyz("0 " + token + " 0\n", "hand.xyz"); }),
                        "hand.xyz:1: \"" + token +
                            "\" is out of range (coordinates must be "
                            "within +-1000000000)"));
  }
}

TEST(ParseXyz, NamesBothLinesOfADuplicate) {
  const std::string text = "0 0 0\n\n1 0 0\n1 2 3\n# x\n1,2,3\n";
  EXPECT_TRUE(hasText(errorOf([&] { parseXyz(text, "hand.xyz"); }),
                      "hand.xyz:6: cube (1,2,3) is already listed on line 4"));
}

TEST(ParseXyz, RefusesBinaryData) {
  const std::string nul("0 0 0\n1 0\0 0\n", 12);
  EXPECT_TRUE(hasText(errorOf([&] { parseXyz(nul, "junk.xyz"); }),
                      "junk.xyz:2:4: unexpected binary data (byte 0x00); is this really an .xyz "
                      "file?"));
  // 0xFF never occurs in UTF-8; a lone continuation byte is invalid too, even in a comment.
  EXPECT_TRUE(hasText(errorOf([] { parseXyz("\xFF\xFE", "junk.xyz"); }),
                      "junk.xyz:1:1: unexpected binary data (byte 0xFF)"));
  EXPECT_TRUE(hasText(errorOf([] { parseXyz("0 0 0 # caf\x80\n", "junk.xyz"); }),
                      "junk.xyz:1:12: unexpected binary data"));
  // Well-formed UTF-8 in a comment is text.
  EXPECT_EQ(parseXyz("# caf\xC3\xA9 \xE2\x82\xAC\n0 0 0\n", "t.xyz").size(), 1u);
}

TEST(WriteXyz, WritesACountCommentAndOneCubePerLine) {
  std::ostringstream out;
  writeXyz(ShapeMap({{1, 0, 0}, {0, 0, 0}, {-1, 2, 3}}, "m"), out);
  EXPECT_EQ(out.str(),
            "# swarmbuild shape map: 3 cubes, one \"x y z\" per line\n-1 2 3\n0 0 0\n1 0 0\n");
}

// --- .layers ----------------------------------------------------------------------------

TEST(ParseLayers, ReadsLayersRowsAndTheOrigin) {
  const ShapeMap dut = parseLayers(
      "; two layers\n"
      "origin -1 2\n"
      "\n"
      "layer 0\n"
      "##.\n"
      ".#   \t\r\n"
      "layer 2\n"
      "; a comment between rows does not count as a row\n"
      "#\n"
      "\n"
      "..#\n",
      "w.layers");
  EXPECT_EQ(dut.cells(), sorted({{-1, 2, 0}, {0, 2, 0}, {0, 3, 0}, {-1, 2, 2}, {1, 3, 2}}));
}

TEST(ParseLayers, TheExampleInTheDocs) {
  const ShapeMap dut = parseLayers(
      "; A tower with a ledge. ';' starts a comment line.\n"
      "origin 10 20\n"
      "\n"
      "layer 0\n"
      "##.\n"
      "##.\n"
      "\n"
      "layer 1\n"
      "##.\n"
      "###\n",
      "docs.layers");
  EXPECT_EQ(dut.cells(), sorted({{10, 20, 0},
                                 {11, 20, 0},
                                 {10, 21, 0},
                                 {11, 21, 0},
                                 {10, 20, 1},
                                 {11, 20, 1},
                                 {10, 21, 1},
                                 {11, 21, 1},
                                 {12, 21, 1}}));
  EXPECT_NO_THROW(validateAdmissible(dut));
}

TEST(ParseLayers, WithoutAnOriginRowIsYAndColumnIsX) {
  const ShapeMap dut = parseLayers("layer 0\n.#\n..#\n", "w.layers");
  EXPECT_EQ(dut.cells(), sorted({{1, 0, 0}, {2, 1, 0}}));
}

TEST(ParseLayers, NamesLineColumnAndCharacterOfABadRow) {
  EXPECT_TRUE(hasText(errorOf([] { parseLayers("; c\nlayer 0\n##\n##o\n", "w.layers"); }),
                      "w.layers:4:3: unexpected character 'o' in a row (expected '#' or '.')"));
  EXPECT_TRUE(hasText(errorOf([] { parseLayers("layer 0\n #\n", "w.layers"); }),
                      "w.layers:2:1: unexpected blank ' ' in a row"));
  EXPECT_TRUE(hasText(errorOf([] { parseLayers("layer 0\n#\t#\n", "w.layers"); }),
                      "w.layers:2:2: unexpected tab in a row"));
  EXPECT_TRUE(hasText(errorOf([] { parseLayers("layer 0\n#\x01#\n", "w.layers"); }),
                      "w.layers:2:2: unexpected binary data (byte 0x01); is this really a "
                      ".layers file?"));
}

TEST(ParseLayers, RefusesARowBeforeAnyLayer) {
  EXPECT_TRUE(hasText(errorOf([] { parseLayers("; c\n##\nlayer 0\n", "w.layers"); }),
                      "w.layers:2: a row before any \"layer Z\" line"));
}

TEST(ParseLayers, RefusesARepeatedLayer) {
  EXPECT_TRUE(hasText(errorOf([] { parseLayers("layer 1\n#\nlayer 0\n#\nlayer 1\n", "w.layers"); }),
                      "w.layers:5: layer 1 is already given on line 1"));
}

TEST(ParseLayers, RefusesBadHeaders) {
  EXPECT_TRUE(hasText(errorOf([] { parseLayers("layer -1\n#\n", "w.layers"); }),
                      "w.layers:1: layer -1 is below the ground"));
  for (const std::string line : {"layer", "layer x", "layer 1 2", "layer 1.0"}) {
    EXPECT_TRUE(hasText(errorOf([&] { parseLayers(line + "\n#\n", "w.layers"); }),
                        "w.layers:1: expected \"layer Z\" with Z an integer"))
        << line;
  }
  EXPECT_TRUE(hasText(errorOf([] { parseLayers("layer 0\norigin 1 1\n", "w.layers"); }),
                      "w.layers:2: \"origin X Y\" must come before the first layer"));
  EXPECT_TRUE(hasText(errorOf([] { parseLayers("origin 1 1\norigin 0 0\n", "w.layers"); }),
                      "w.layers:2: the origin is already given on line 1"));
  EXPECT_TRUE(hasText(errorOf([] { parseLayers("origin 1\n", "w.layers"); }),
                      "w.layers:1: expected \"origin X Y\""));
}

TEST(WriteLayers, WritesFullRectanglesForTheLayersThatHoldCubes) {
  std::ostringstream out;
  writeLayers(ShapeMap({{1, 1, 0}, {2, 2, 0}, {1, 2, 2}}, "m"), out);
  EXPECT_EQ(out.str(),
            "; swarmbuild shape map: 3 cubes; '#' is a cube, '.' empty\n"
            "origin 1 1\n"
            "layer 0\n#.\n.#\n"
            "layer 2\n..\n#.\n");
}

TEST(WriteLayers, RefusesCubesBelowTheGroundAndHugeBoxes) {
  std::ostringstream out;
  EXPECT_TRUE(
      hasText(errorOf([&] {
                writeLayers(ShapeMap({{-1000000000, 0, 0}, {1000000000, 1000000000, 5}}, "m"), out);
              }),
              "m: cannot write .layers: 2 layers of 2000000001 x 1000000001 cells exceed"));
  EXPECT_TRUE(hasText(errorOf([&] {
                        writeLayers(ShapeMap({{0, 0, -1}}, "m"), out);
                      }),
                      "m: cannot write .layers: the map reaches z = -1"));
}

// --- .vox -------------------------------------------------------------------------------

TEST(ParseVox, ReadsAHandMadeFileAndDropsItToTheGround) {
  for (uint32_t version : {150u, 200u}) {
    const ShapeMap dut = parseVox(handMadeVox(version), "m.vox");
    // z - 2 (the lowest voxel); x and y as in the file.
    EXPECT_EQ(dut.cells(), sorted({{0, 0, 0}, {2, 3, 0}, {1, 1, 2}})) << version;
  }
}

TEST(ParseVox, RefusesOtherVersions) {
  EXPECT_TRUE(hasText(errorOf([] { parseVox(handMadeVox(151), "m.vox"); }),
                      "m.vox: byte 4: unsupported .vox version 151 (expected 150 or 200)"));
}

TEST(ParseVox, RefusesTextWithAClearMessage) {
  EXPECT_TRUE(hasText(errorOf([] { parseVox("0 0 0\n", "m.vox"); }),
                      "m.vox: byte 0: expected the magic \"VOX \" of a MagicaVoxel file, found "
                      "\"0 0 \"; is this really a .vox file?"));
  EXPECT_TRUE(hasText(errorOf([] { parseVox("", "m.vox"); }), "found \"\""));
}

TEST(ParseVox, EveryTruncationIsAnErrorNamingTheOffset) {
  const std::string whole = handMadeVox();
  for (std::size_t n = 0; n < whole.size(); ++n) {
    const std::string message = errorOf([&] { parseVox(whole.substr(0, n), "m.vox"); });
    EXPECT_TRUE(hasText(message, "m.vox: byte ")) << n;
  }
  // Cut inside the MAIN chunk: its header promises more than is left.
  EXPECT_TRUE(hasText(errorOf([&] { parseVox(whole.substr(0, 70), "m.vox"); }),
                      "m.vox: byte 20: expected the MAIN chunk's children"));
  EXPECT_TRUE(hasText(errorOf([&] { parseVox(whole.substr(0, 70), "m.vox"); }),
                      "(1140 bytes), but the file ends at byte 70"));
  EXPECT_TRUE(hasText(errorOf([&] { parseVox(whole.substr(0, 6), "m.vox"); }),
                      "m.vox: byte 4: expected the version (int32) (4 bytes), but the file ends "
                      "at byte 6"));
}

TEST(ParseVox, RefusesChunksThatOverrunTheirParent) {
  // The XYZI chunk says 5 voxels but holds 3 (its size is consistent with MAIN's).
  std::string xyzi = voxXyzi({{{0, 0, 0, 1}}, {{1, 0, 0, 1}}, {{2, 0, 0, 1}}});
  xyzi.replace(12, 4, le32(5));
  const std::string bytes = voxFile(150, voxSize(3, 1, 1) + xyzi);
  // Header 8 + MAIN header 12 + SIZE 24 + XYZI header 12 + count 4 + 3 voxels = byte 72.
  EXPECT_TRUE(hasText(errorOf([&] { parseVox(bytes, "m.vox"); }),
                      "m.vox: byte 72: expected voxel 4 of 5 (x, y, z, color) (4 bytes), but "
                      "the \"XYZI\" chunk ends at byte 72"));

  std::string overrun = voxFile(150, voxSize(1, 1, 1) + voxXyzi({{{0, 0, 0, 1}}}));
  // SIZE claims 13 content bytes: the next "chunk" starts inside the XYZI header and its
  // sizes are garbage, which must be caught as such.
  overrun.replace(24, 4, le32(13));
  EXPECT_TRUE(hasText(errorOf([&] { parseVox(overrun, "m.vox"); }),
                      "m.vox: byte 57: expected the \"YZI\\x08\" chunk's children (16777216 "
                      "bytes), but the MAIN chunk ends at byte 64"));

  std::string negative = voxFile(150, voxSize(1, 1, 1) + voxXyzi({{{0, 0, 0, 1}}}));
  negative.replace(24, 4, le32(0xFFFFFFFF));
  EXPECT_TRUE(hasText(errorOf([&] { parseVox(negative, "m.vox"); }),
                      "m.vox: byte 24: the \"SIZE\" chunk's content size is -1 (expected a size "
                      ">= 0)"));

  EXPECT_TRUE(hasText(errorOf([] { parseVox(handMadeVox() + "xx", "m.vox"); }),
                      "2 unexpected bytes after the MAIN chunk"));
}

TEST(ParseVox, RefusesMultipleModels) {
  const std::string bytes =
      voxFile(150, voxChunk("PACK", le32(3)) + voxSize(2, 2, 2) + voxXyzi({{{0, 0, 0, 1}}}) +
                       voxSize(2, 2, 2) + voxXyzi({{{1, 1, 1, 1}}}) + voxSize(1, 1, 1) +
                       voxXyzi({{{0, 0, 0, 1}}}));
  EXPECT_TRUE(hasText(errorOf([&] { parseVox(bytes, "m.vox"); }),
                      "m.vox: the file holds 3 models; multiple models are not supported"));
}

TEST(ParseVox, RefusesVoxelsOutsideTheSizeAndDuplicates) {
  EXPECT_TRUE(
      hasText(errorOf([] {
                parseVox(voxFile(150, voxSize(2, 2, 2) + voxXyzi({{{0, 2, 0, 1}}})), "m.vox");
              }),
              "m.vox: byte 60: voxel (0,2,0) lies outside the model's SIZE 2 x 2 x 2"));
  EXPECT_TRUE(
      hasText(errorOf([] {
                parseVox(voxFile(150, voxSize(2, 2, 2) + voxXyzi({{{1, 1, 1, 1}}, {{1, 1, 1, 3}}})),
                         "m.vox");
              }),
              "m.vox: byte 64: voxel (1,1,1) is listed twice"));
  EXPECT_TRUE(hasText(errorOf([] { parseVox(voxFile(150, voxSize(0, 2, 2)), "m.vox"); }),
                      "m.vox: byte 32: the model size along x is 0 (expected 1 to 256)"));
  EXPECT_TRUE(hasText(errorOf([] {
                        parseVox(voxFile(150, voxXyzi({{{0, 0, 0, 1}}})), "m.vox");
                      }),
                      "an XYZI chunk before any SIZE chunk"));
}

TEST(ParseVox, RefusesAFileWithoutVoxels) {
  EXPECT_TRUE(
      hasText(errorOf([] { parseVox(voxFile(150, voxSize(2, 2, 2) + voxXyzi({})), "m.vox"); }),
              "m.vox: no voxels"));
  EXPECT_TRUE(hasText(errorOf([] { parseVox(voxFile(150, voxSize(2, 2, 2)), "m.vox"); }),
                      "m.vox: no XYZI chunk"));
}

TEST(ParseVox, CorruptedFilesGiveErrorsNeverCrashes) {
  // Random bytes overwritten, 1 to 4 a file. Each file parses to a map that its SIZE chunk
  // allows, or gives an Error that names the file; a damaged palette changes nothing.
  const std::string whole = handMadeVox(200);
  const std::vector<Cell> original = parseVox(whole, "m.vox").cells();
  const std::size_t sizeEnd = whole.find("SIZE") + 24;    // the end of its x, y, z
  const std::size_t paletteAt = whole.find("RGBA") + 12;  // the RGBA chunk's 1024 bytes
  ASSERT_EQ(whole.substr(paletteAt, 1024), std::string(1024, '\x7f'));
  std::mt19937 random(12345);
  int errors = 0, parsed = 0, paletteOnly = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    std::string bytes = whole;
    const int flips = 1 + trial % 4;
    bool inPalette = true;  // every damaged byte lies in the palette
    bool sizeKept = true;   // none lies before the end of the SIZE chunk: it says 3 x 4 x 5
    for (int k = 0; k < flips; ++k) {
      const auto value = static_cast<char>(random() & 0xFF);
      const std::size_t at = random() % bytes.size();
      bytes[at] = value;
      inPalette = inPalette && at >= paletteAt && at < paletteAt + 1024;
      sizeKept = sizeKept && at >= sizeEnd;
    }
    try {
      const ShapeMap dut = parseVox(bytes, "m.vox");
      ++parsed;
      ASSERT_FALSE(dut.empty()) << trial;
      EXPECT_EQ(dut.bounds().min().z(), 0) << trial;  // dropped to the ground
      // Inside the declared size (a .vox model is at most 256 a side, whatever it declares).
      const Cell limit = sizeKept ? Cell{3, 4, 5} : Cell{256, 256, 256};
      for (const Cell& c : dut.cells()) {
        EXPECT_TRUE(c.x >= 0 && c.y >= 0 && c.z >= 0 && c.x < limit.x && c.y < limit.y &&
                    c.z < limit.z)
            << trial << ": " << toString(c) << " outside " << toString(limit);
      }
      if (inPalette) {
        ++paletteOnly;
        EXPECT_EQ(dut.cells(), original) << trial;
      }
    } catch (const Error& e) {
      ++errors;
      // The file, then the byte at fault (inside the file) or what the whole file lacks.
      const std::string message = e.what();
      std::smatch at;
      if (std::regex_search(message, at, std::regex("^m\\.vox: byte ([0-9]+): ."))) {
        EXPECT_LE(std::stoul(at[1]), bytes.size()) << trial << ": " << message;
      } else {
        EXPECT_TRUE(std::regex_search(message, std::regex("^m\\.vox: (no |the file holds )")))
            << trial << ": " << message;
      }
      EXPECT_FALSE(inPalette) << trial << ": " << message;
    }
  }
  // Both outcomes are common (578 errors and 2192 palette-only files with this seed), so
  // both sets of checks above have run.
  EXPECT_GE(errors, 400);
  EXPECT_GE(paletteOnly, 1500);
  EXPECT_GT(parsed, paletteOnly);  // some damage outside the palette still parses
}

TEST(WriteVox, RefusesMapsTooBigForAModelAndEmptyMaps) {
  std::ostringstream out;
  EXPECT_TRUE(hasText(errorOf([&] {
                        writeVox(ShapeMap({{0, 0, 0}, {256, 0, 0}}, "m"), out);
                      }),
                      "m: cannot write .vox: the map spans 257 cells along x; a .vox model holds "
                      "at most 256"));
  EXPECT_TRUE(hasText(errorOf([&] { writeVox(ShapeMap({}, "m"), out); }), "no cubes"));
  std::ostringstream fits;
  writeVox(ShapeMap({{0, 0, 0}, {0, 0, 255}}, "m"), fits);
  EXPECT_EQ(parseVox(fits.str(), "m.vox").size(), 2u);
}

// --- .binvox ----------------------------------------------------------------------------

TEST(ParseBinvox, ReadsAHandMadeGridWithTheAxisMapping) {
  // dim 2 3 4: index = x * 12 + z * 4 + y (binvox axes; y is up). Runs fill indices 5 and 23:
  // index 5 is binvox (0, 1, 1) and index 23 is binvox (1, 3, 2). Ours = (x, 3 - 1 - z, y):
  // (0, 1, 1) and (1, 0, 3); dropped by the lowest z (1): (0, 1, 0) and (1, 0, 2).
  const std::string bytes = binvoxHeader("2 3 4") + runs({{0, 5}, {1, 1}, {0, 17}, {1, 1}});
  const ShapeMap dut = parseBinvox(bytes, "m.binvox");
  EXPECT_EQ(dut.cells(), sorted({{0, 1, 0}, {1, 0, 2}}));
}

TEST(ParseBinvox, BinvoxUpBecomesOurZ) {
  // The first three indices of a 3^3 grid are binvox y = 0, 1, 2 at x = z = 0: a column.
  const ShapeMap dut = parseBinvox(binvoxHeader("3 3 3") + runs({{1, 3}, {0, 24}}), "m.binvox");
  EXPECT_EQ(dut.cells(), sorted({{0, 2, 0}, {0, 2, 1}, {0, 2, 2}}));
  // Binvox z = 2 (the far end of its z axis) lands at our y = 0.
  const ShapeMap far =
      parseBinvox(binvoxHeader("3 3 3") + runs({{0, 8}, {1, 1}, {0, 18}}), "m.binvox");
  EXPECT_EQ(far.cells(), (std::vector<Cell>{{0, 0, 0}}));
}

TEST(ParseBinvox, RefusesABadHeader) {
  EXPECT_TRUE(hasText(errorOf([] { parseBinvox("0 0 0\n", "m.binvox"); }),
                      "m.binvox:1: expected the header \"#binvox 1\", found \"0 0 0\"; is this "
                      "really a .binvox file?"));
  EXPECT_TRUE(
      hasText(errorOf([] { parseBinvox("#binvox 2\ndim 1 1 1\ndata\n\x01\x01", "m.binvox"); }),
              "m.binvox:1: expected the header \"#binvox 1\""));
  EXPECT_TRUE(hasText(errorOf([] { parseBinvox("", "m.binvox"); }),
                      "m.binvox:1: expected the header \"#binvox 1\", found \"\""));
  EXPECT_TRUE(hasText(errorOf([] { parseBinvox("#binvox 1\ndim 2 2 2\n", "m.binvox"); }),
                      "m.binvox:2: the header ends without a \"data\" line"));
  EXPECT_TRUE(hasText(errorOf([] { parseBinvox("#binvox 1\ndata\n", "m.binvox"); }),
                      "m.binvox:2: \"data\" before any \"dim D W H\" line"));
  EXPECT_TRUE(hasText(errorOf([] { parseBinvox("#binvox 1\ncolour red\ndata\n", "m.binvox"); }),
                      "m.binvox:2: unexpected header line \"colour red\""));
}

TEST(ParseBinvox, RefusesBadDims) {
  for (const std::string dims : {"0 4 4", "4 -1 4", "4 4 5000", "4 4 x", "4 4 1.5"}) {
    EXPECT_TRUE(hasText(errorOf([&] { parseBinvox(binvoxHeader(dims), "m.binvox"); }),
                        "m.binvox:2: bad dim"))
        << dims;
  }
  EXPECT_TRUE(hasText(errorOf([] { parseBinvox(binvoxHeader("4 4"), "m.binvox"); }),
                      "m.binvox:2: expected \"dim D W H\" with 3 numbers, found 2"));
  EXPECT_TRUE(hasText(errorOf([] { parseBinvox(binvoxHeader("2048 2048 2048"), "m.binvox"); }),
                      "m.binvox:2: the grid 2048 x 2048 x 2048 holds 8589934592 voxels; at most "
                      "1073741824 are supported"));
}

TEST(ParseBinvox, RefusesRunsThatDoNotCoverTheGridExactly) {
  const std::string header = "#binvox 1\ndim 2 2 2\ndata\n";  // data at byte 25
  EXPECT_TRUE(hasText(errorOf([&] {
                        parseBinvox(header + runs({{0, 5}, {1, 4}}), "m.binvox");
                      }),
                      "m.binvox: byte 27: a run of 4 voxels overflows the grid: only 3 of its 8 "
                      "voxels remain"));
  EXPECT_TRUE(hasText(errorOf([&] {
                        parseBinvox(header + runs({{1, 5}}), "m.binvox");
                      }),
                      "m.binvox: byte 27: the data ends after 5 of the 8 voxels"));
  EXPECT_TRUE(hasText(errorOf([&] {
                        parseBinvox(header + runs({{1, 4}}) + "\x01", "m.binvox");
                      }),
                      "m.binvox: byte 27: a value byte without its count byte"));
  EXPECT_TRUE(hasText(errorOf([&] {
                        parseBinvox(header + runs({{1, 8}}) + "\n", "m.binvox");
                      }),
                      "m.binvox: byte 27: 1 unexpected bytes after the last of the 8 voxels"));
  EXPECT_TRUE(hasText(errorOf([&] {
                        parseBinvox(header + runs({{2, 8}}), "m.binvox");
                      }),
                      "m.binvox: byte 25: voxel value 2 (expected 0 or 1)"));
  EXPECT_TRUE(hasText(errorOf([&] {
                        parseBinvox(header + runs({{1, 0}, {1, 8}}), "m.binvox");
                      }),
                      "m.binvox: byte 26: run length 0 (expected 1 to 255)"));
  EXPECT_TRUE(hasText(errorOf([&] {
                        parseBinvox(header + runs({{0, 8}}), "m.binvox");
                      }),
                      "m.binvox: no voxels"));
}

TEST(ParseBinvox, CorruptedFilesGiveErrorsNeverCrashes) {
  std::ostringstream out;
  writeBinvox(lShapedWall(), out);
  const std::string whole = out.str();
  for (std::size_t n = 0; n < whole.size(); ++n) {
    EXPECT_FALSE(errorOf([&] { parseBinvox(whole.substr(0, n), "m.binvox"); }).empty()) << n;
  }
  std::mt19937 random(54321);
  for (int trial = 0; trial < 3000; ++trial) {
    std::string bytes = whole;
    bytes[random() % bytes.size()] = static_cast<char>(random() & 0xFF);
    try {
      parseBinvox(bytes, "m.binvox");
    } catch (const Error&) {
    }
  }
}

TEST(WriteBinvox, RefusesGridsOverTheLimit) {
  std::ostringstream out;
  EXPECT_TRUE(hasText(errorOf([&] {
                        writeBinvox(ShapeMap({{0, 0, 0}, {0, 1024, 0}}, "m"), out);
                      }),
                      "m: cannot write .binvox: a cube grid of side 1025 exceeds 1073741824 "
                      "voxels"));
  EXPECT_TRUE(hasText(errorOf([&] {
                        writeBinvox(ShapeMap({{-1000000000, 0, 0}, {1000000000, 0, 0}}, "m"), out);
                      }),
                      "a cube grid of side 2000000001 exceeds"));
}

// --- Round trips ------------------------------------------------------------------------

TEST(RoundTrip, TextFormatsReadBackExactly) {
  const ShapeMap wall = lShapedWall();
  ASSERT_NO_THROW(validateAdmissible(wall));
  std::ostringstream xyz, layers;
  writeXyz(wall, xyz);
  writeLayers(wall, layers);
  EXPECT_EQ(parseXyz(xyz.str(), "w.xyz").cells(), wall.cells());
  EXPECT_EQ(parseLayers(layers.str(), "w.layers").cells(), wall.cells());
}

TEST(RoundTrip, VoxelFormatsReadBackShiftedToTheOrigin) {
  const ShapeMap wall = lShapedWall();
  std::ostringstream vox, binvox;
  writeVox(wall, vox);
  writeBinvox(wall, binvox);
  EXPECT_EQ(parseVox(vox.str(), "w.vox").cells(), atOrigin(wall));
  EXPECT_EQ(parseBinvox(binvox.str(), "w.binvox").cells(), atOrigin(wall));
}

TEST(RoundTrip, BinvoxRunsLongerThan255) {
  // A 1 x 1 x 600 tower sits in a 600^3 grid: runs of zeros far longer than one count byte.
  std::vector<Cell> cells;
  for (int32_t z = 0; z < 600; ++z) cells.push_back({0, 0, z});
  const ShapeMap tower(cells, "tower");
  std::ostringstream out;
  writeBinvox(tower, out);
  EXPECT_EQ(parseBinvox(out.str(), "t.binvox").cells(), tower.cells());
}

TEST(RoundTrip, EveryFormatThroughFiles) {
  const TempDir dir;
  const ShapeMap wall = lShapedWall();
  const std::vector<std::pair<std::string, void (*)(const ShapeMap&, std::ostream&)>> writers = {
      {"w.xyz", writeXyz},       {"w.TXT", writeXyz}, {"w.csv", writeXyz},
      {"w.layers", writeLayers}, {"w.vox", writeVox}, {"w.binvox", writeBinvox}};
  for (const auto& [name, write] : writers) {
    std::ostringstream out;
    write(wall, out);
    const std::string path = dir.write(name, out.str());
    const ShapeMap dut = readShapeFile(path);
    EXPECT_EQ(dut.source(), path);
    const bool voxel = name.ends_with(".vox") || name.ends_with(".binvox");
    EXPECT_EQ(dut.cells(), voxel ? atOrigin(wall) : wall.cells()) << name;
  }
}

// --- readShapeFile and loadShape --------------------------------------------------------

TEST(ReadShapeFile, ReadsHandWrittenFilesOfEveryFormat) {
  const TempDir dir;
  EXPECT_EQ(readShapeFile(dir.write("a.csv", "0,0,0\n0,0,1\n")).size(), 2u);
  EXPECT_EQ(readShapeFile(dir.write("a.layers", "layer 0\n##\nlayer 1\n.#\n")).cells(),
            sorted({{0, 0, 0}, {1, 0, 0}, {1, 0, 1}}));
  const std::string vox =
      voxFile(150, voxSize(4, 4, 4) + voxXyzi({{{3, 3, 1, 1}}, {{3, 3, 2, 1}}}));
  EXPECT_EQ(readShapeFile(dir.write("a.vox", vox)).cells(), sorted({{3, 3, 0}, {3, 3, 1}}));
  EXPECT_EQ(
      readShapeFile(dir.write("a.binvox", binvoxHeader("3 3 3") + runs({{1, 3}, {0, 24}}))).size(),
      3u);
}

TEST(ReadShapeFile, MissingFileOrDirectory) {
  const TempDir dir;
  const std::string missing = (dir.path() / "nope.xyz").string();
  EXPECT_TRUE(hasText(errorOf([&] { readShapeFile(missing); }),
                      missing + ": cannot open the file (No such file or directory)"));
  const std::string folder = (dir.path() / "folder.xyz").string();
  fs::create_directory(folder);
  EXPECT_TRUE(hasText(errorOf([&] { readShapeFile(folder); }),
                      folder + ": cannot open the file (it is a directory)"));
}

TEST(ReadShapeFile, UnknownExtension) {
  const TempDir dir;
  const std::string path = dir.write("a.obj", "v 0 0 0\n");
  EXPECT_TRUE(hasText(errorOf([&] { readShapeFile(path); }),
                      path + ": unknown shape-map extension \".obj\""));
}

TEST(ReadShapeFile, EmptyFileHasNoCubes) {
  const TempDir dir;
  const std::string path = dir.write("empty.xyz", "");
  EXPECT_TRUE(
      hasText(errorOf([&] { readShapeFile(path); }), path + ": the shape map has no cubes"));
}

TEST(ReadShapeFile, BadTokenNamesFileAndLine) {
  const TempDir dir;
  const std::string path = dir.write("hand.xyz", "0 0 0\n\n0 0 1\n0 0 2\n# c\n1 0 0\n0 1.5 0\n");
  EXPECT_TRUE(
      hasText(errorOf([&] { readShapeFile(path); }), path + ":7: \"1.5\" is not an integer"));
}

TEST(ReadShapeFile, BelowTheGroundIsInadmissible) {
  const TempDir dir;
  const std::string path = dir.write("low.xyz", "0 0 0\n0 0 -1\n");
  EXPECT_TRUE(hasText(errorOf([&] { readShapeFile(path); }),
                      path + ": cube (0,0,-1) is below the ground plane (z must be >= 0)"));
}

TEST(ReadShapeFile, FloatingPartsAreNamedByOneCubeEach) {
  const TempDir dir;
  const std::string path = dir.write("float.xyz", "0 0 0\n0 0 1\n5 5 3\n5 5 4\n9 9 2\n");
  const std::string message = errorOf([&] { readShapeFile(path); });
  EXPECT_TRUE(hasText(message, path + ": 2 parts are not connected to the ground"));
  EXPECT_TRUE(hasText(message, "the part holding (5,5,3) (2 cubes)"));
  EXPECT_TRUE(hasText(message, "the part holding (9,9,2) (1 cubes)"));
}

TEST(ReadShapeFile, DuplicatesNameBothLines) {
  const TempDir dir;
  const std::string path = dir.write("dup.txt", "0 0 0\n0 0 1\n0,0,0\n");
  EXPECT_TRUE(hasText(errorOf([&] { readShapeFile(path); }),
                      path + ":3: cube (0,0,0) is already listed on line 1"));
}

TEST(ReadShapeFile, ContentThatDoesNotMatchTheExtension) {
  const TempDir dir;
  const std::string textAsVox = dir.write("text.vox", "0 0 0\n0 0 1\n");
  EXPECT_TRUE(hasText(errorOf([&] { readShapeFile(textAsVox); }),
                      textAsVox + ": byte 0: expected the magic \"VOX \""));
  EXPECT_TRUE(hasText(errorOf([&] { readShapeFile(textAsVox); }), "is this really a .vox file?"));

  const std::string voxAsXyz = dir.write("model.xyz", handMadeVox());
  EXPECT_TRUE(hasText(errorOf([&] { readShapeFile(voxAsXyz); }),
                      voxAsXyz + ":1:5: unexpected binary data (byte 0x96); is this really an "
                                 ".xyz file?"));
  const std::string textAsBinvox = dir.write("text.binvox", "0 0 0\n");
  EXPECT_TRUE(
      hasText(errorOf([&] { readShapeFile(textAsBinvox); }), "is this really a .binvox file?"));
}

TEST(ReadShapeFile, TruncatedAndMultiModelVox) {
  const TempDir dir;
  const std::string whole = handMadeVox();
  const std::string truncated = dir.write("cut.vox", whole.substr(0, whole.size() - 3));
  EXPECT_TRUE(hasText(errorOf([&] { readShapeFile(truncated); }),
                      truncated + ": byte 20: expected the MAIN chunk's children"));
  const std::string multi =
      dir.write("multi.vox", voxFile(200, voxSize(1, 1, 1) + voxXyzi({{{0, 0, 0, 1}}}) +
                                              voxSize(1, 1, 1) + voxXyzi({{{0, 0, 0, 1}}})));
  EXPECT_TRUE(hasText(errorOf([&] { readShapeFile(multi); }),
                      multi + ": the file holds 2 models; multiple models are not supported"));
}

TEST(ReadShapeFile, BadBinvoxHeaderAndRunOverflow) {
  const TempDir dir;
  const std::string header = dir.write("h.binvox", "#binvox 1\ndim 2 2\ndata\n");
  EXPECT_TRUE(hasText(errorOf([&] { readShapeFile(header); }),
                      header + ":2: expected \"dim D W H\" with 3 numbers, found 2"));
  const std::string overflow =
      dir.write("o.binvox", "#binvox 1\ndim 2 2 2\ndata\n" + runs({{1, 200}}));
  EXPECT_TRUE(hasText(errorOf([&] { readShapeFile(overflow); }),
                      overflow + ": byte 25: a run of 200 voxels overflows the grid"));
}

TEST(ReadShapeFile, AbsurdCoordinatesAreRefusedByTheirExtent) {
  const TempDir dir;
  // Two cubes two billion cells apart: refused from the bounding box, without any grid.
  const std::string path = dir.write("far.xyz", "-1000000000 0 0\n1000000000 0 0\n");
  EXPECT_TRUE(hasText(errorOf([&] { readShapeFile(path); }),
                      path + ": the map spans 2000000001 cells along x (from -1000000000 to "
                             "1000000000); at most 65536 are supported"));
}

TEST(LoadShape, ReadsAnExistingFile) {
  const TempDir dir;
  const std::string path = dir.write("tower.xyz", "0 0 0\n0 0 1\n");
  const ShapeMap dut = loadShape(path);
  EXPECT_EQ(dut.cells(), sorted({{0, 0, 0}, {0, 0, 1}}));
}

TEST(LoadShape, FallsBackToBuiltInShapes) {
  // The build embeds every maps/*.xyz; none missing is a broken build, not a reason to skip.
  std::vector<std::string> files;
  for (const fs::directory_entry& e :
       fs::directory_iterator(fs::path(SWARMBUILD_SOURCE_DIR) / "maps")) {
    if (e.path().extension() == ".xyz") files.push_back(e.path().stem().string());
  }
  std::sort(files.begin(), files.end());
  std::vector<std::string> names;
  for (const BuiltinShape& s : builtinShapes()) names.emplace_back(s.name);
  ASSERT_FALSE(names.empty()) << "no built-in shapes in this build";
  EXPECT_EQ(names, files);
  for (const BuiltinShape& s : builtinShapes()) {
    const std::string name(s.name);
    const ShapeMap dut = loadShape(name);
    EXPECT_EQ(dut.source(), name);
    EXPECT_EQ(dut.cells(), loadBuiltinShape(s).cells()) << name;
    EXPECT_FALSE(dut.empty()) << name;
  }
}

TEST(LoadShape, NeitherFileNorBuiltInListsTheBuiltIns) {
  std::string names;
  for (const BuiltinShape& s : builtinShapes()) {
    if (!names.empty()) names += ", ";
    names += s.name;
  }
  EXPECT_TRUE(hasText(errorOf([] { loadShape("no_such_shape_42"); }),
                      "no_such_shape_42: no such file, and not a built-in shape (built-ins: " +
                          names + "; generated: pyramid:BASE, sponge:LEVEL)"));
}

}  // namespace
}  // namespace swarmbuild
