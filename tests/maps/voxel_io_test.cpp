// The binary voxel formats (maps/voxel_io.cpp): .vox and .binvox read, refused and written.
#include "tests/support/shape_io_fixtures.hpp"

#include "maps/shape_io.hpp"

#include <gtest/gtest.h>

namespace swarmbuild {
namespace {

using namespace shape_io_testing;  // NOLINT(google-build-using-namespace)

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

}  // namespace
}  // namespace swarmbuild
