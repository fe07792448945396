#include "maps/shape_generators.hpp"

#include "maps/builtin_shapes.hpp"
#include "maps/error.hpp"
#include "maps/shape_io.hpp"

#include <gtest/gtest.h>

#include <string>

namespace swarmbuild {
namespace {

TEST(ShapeGeneratorsTest, PyramidMatchesTheBuiltinAndTheFormula) {
  EXPECT_EQ(steppedPyramid(23).cells(), loadBuiltinShape(*findBuiltinShape("pyramid")).cells());
  // Layers (2m+1)^2, (2m-1)^2, ..., 1: (m+1)(2m+1)(2m+3)/3 cubes.
  EXPECT_EQ(steppedPyramid(79).size(), 40u * 79 * 81 / 3);
  EXPECT_EQ(steppedPyramid(1).size(), 1u);
}

TEST(ShapeGeneratorsTest, SpongeHasTwentyTimesMoreCubesPerLevel) {
  EXPECT_EQ(mengerSponge(0).size(), 1u);
  EXPECT_EQ(mengerSponge(1).size(), 20u);
  EXPECT_EQ(mengerSponge(2).size(), 400u);
  EXPECT_EQ(mengerSponge(3).size(), 8000u);
  const ShapeMap level1 = mengerSponge(1);
  EXPECT_FALSE(level1.contains({1, 1, 0}));  // the tunnel through the bottom face
  EXPECT_FALSE(level1.contains({1, 1, 1}));  // the centre
  EXPECT_TRUE(level1.contains({0, 0, 0}));
  validateAdmissible(mengerSponge(3));
}

TEST(ShapeGeneratorsTest, SpecsResolveThroughLoadShape) {
  EXPECT_EQ(loadShape("sponge:2").size(), 400u);
  EXPECT_EQ(loadShape("pyramid:5").source(), "pyramid:5");
  EXPECT_FALSE(generateShape("hand").has_value());
  EXPECT_FALSE(generateShape("cube:3").has_value());
  for (const char* bad :
       {"pyramid:4", "pyramid:x", "pyramid:", "pyramid:-1", "sponge:9", "sponge:1.5"}) {
    SCOPED_TRACE(bad);
    try {
      generateShape(bad);
      FAIL();
    } catch (const Error& e) {
      EXPECT_EQ(std::string(e.what()).rfind(std::string(bad) + ": expected", 0), 0u) << e.what();
    }
  }
}

}  // namespace
}  // namespace swarmbuild
