#include "planner/lattice_world.hpp"

#include "maps/error.hpp"

#include <fmt/format.h>

namespace swarmbuild {

std::string_view toString(LatticeWorld world) {
  switch (world) {
    case LatticeWorld::k3d:
      return "3d";
    case LatticeWorld::kPlanar:
      return "planar";
    case LatticeWorld::k3dOpen:
      return "3d-open";
  }
  return "?";
}

LatticeWorld parseLatticeWorld(std::string_view text) {
  if (text == "3d") return LatticeWorld::k3d;
  if (text == "planar") return LatticeWorld::kPlanar;
  if (text == "3d-open") return LatticeWorld::k3dOpen;
  throw Error(fmt::format("--world \"{}\": unknown world; expected 3d, planar or 3d-open", text));
}

void validateForWorld(const ShapeMap& map, LatticeWorld world) {
  if (world != LatticeWorld::kPlanar) return;
  for (const Cell& c : map.cells()) {
    if (c.z != 0) {
      throw Error(fmt::format(
          "{}: the cube at {} is above z = 0: the planar world (--world planar) has one layer",
          map.source(), toString(c)));
    }
  }
}

}  // namespace swarmbuild
