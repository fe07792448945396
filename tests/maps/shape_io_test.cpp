#include "maps/shape_io.hpp"

#include "tests/support/shape_io_fixtures.hpp"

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

using namespace shape_io_testing;  // NOLINT(google-build-using-namespace)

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

TEST(RoundTrip, TextFormatsReadBackExactly) {
  const ShapeMap wall = lShapedWall();
  ASSERT_NO_THROW(validateAdmissible(wall));
  std::ostringstream xyz, layers;
  writeXyz(wall, xyz);
  writeLayers(wall, layers);
  EXPECT_EQ(parseXyz(xyz.str(), "w.xyz").cells(), wall.cells());
  EXPECT_EQ(parseLayers(layers.str(), "w.layers").cells(), wall.cells());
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
