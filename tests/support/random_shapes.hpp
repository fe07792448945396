#pragma once
// Random admissible shapes and legally reached partial states, for property tests.

#include "maps/shape_map.hpp"
#include "planner/random.hpp"

#include <algorithm>
#include <set>
#include <string>
#include <vector>

namespace swarmbuild::test_support {

/// A random shape of `cubes` cubes (at most half the box) grown face by face from the ground
/// inside a box of side `side`: connected to the ground by construction, so admissible.
inline ShapeMap randomShape(Rng& rng, int cubes, int side, const std::string& name) {
  cubes = std::min(cubes, side * side * side / 2);
  std::set<Cell> cells;
  std::vector<Cell> list;
  const auto inBox = [&](Cell c) {
    return c.x >= 0 && c.y >= 0 && c.z >= 0 && c.x < side && c.y < side && c.z < side;
  };
  while (static_cast<int>(list.size()) < cubes) {
    Cell c;
    // One time in five start a new footing on the ground; otherwise grow from a cube.
    if (list.empty() || rng.uniformBelow(5) == 0) {
      c = {static_cast<int32_t>(rng.uniformBelow(side)),
           static_cast<int32_t>(rng.uniformBelow(side)), 0};
    } else {
      c = list[rng.uniformBelow(list.size())] + kFaceOffsets[rng.uniformBelow(6)];
    }
    if (inBox(c) && cells.insert(c).second) list.push_back(c);
  }
  return ShapeMap(list, name);
}

/// A random planar shape (every cube at z == 0, for the planar world) of `cubes` cubes (at most
/// half the square) inside a square of side `side`: any set of cells of the plane stands on the
/// substrate, so admissible.
inline ShapeMap randomPlanarShape(Rng& rng, int cubes, int side, const std::string& name) {
  cubes = std::min(cubes, side * side / 2);
  std::set<Cell> cells;
  std::vector<Cell> list;
  while (static_cast<int>(list.size()) < cubes) {
    const Cell c{static_cast<int32_t>(rng.uniformBelow(side)),
                 static_cast<int32_t>(rng.uniformBelow(side)), 0};
    if (cells.insert(c).second) list.push_back(c);
  }
  return ShapeMap(list, name);
}

}  // namespace swarmbuild::test_support
