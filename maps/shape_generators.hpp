#pragma once

#include "maps/shape_map.hpp"

#include <optional>
#include <string_view>

namespace swarmbuild {

/// A solid stepped pyramid: square layers base x base, (base-2) x (base-2), ... down to 1x1
/// (base odd, >= 1). base 23 gives the 2,300-cube built-in; base 79 gives 85,320 cubes.
ShapeMap steppedPyramid(int base);

/// A Menger sponge of the given level (>= 0) standing on the ground: a 3^level cube with the
/// middle tunnels removed at every scale, so it is full of loops and tunnels. Level 3 has
/// 8,000 cubes.
ShapeMap mengerSponge(int level);

/// Shapes made by a formula, named "pyramid:BASE" or "sponge:LEVEL". Returns nullopt when
/// `spec` is not of that form; throws Error naming the spec when the parameter is bad.
std::optional<ShapeMap> generateShape(std::string_view spec);

}  // namespace swarmbuild
