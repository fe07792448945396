#pragma once

#include "maps/shape_map.hpp"
#include "planner/config_fields.hpp"

#include <string>
#include <string_view>

namespace swarmbuild {

/// Which world the lattice rules are decided in (DESIGN.md sections 1 and 1b). Carried by
/// AssemblyState, so that every user of the rules (the sampler, site safety, the planner node,
/// ConstructionWorld::deposit, replay) sees the same world.
enum class LatticeWorld {
  k3d,      ///< Cubes anywhere at z >= 0; a cell is reachable through free cells of z >= 0.
  kPlanar,  ///< One layer, z == 0, under a lid: reachable only through free cells of the plane.
  /// The 3-D world under the paper's rules (its section 3 ignores hollow shapes): every empty
  /// cell counts as reachable from outside, so an enclosed cell is never refused as sealed.
  k3dOpen,
};

/// "3d", "planar" or "3d-open", for flags, texts and JSON.
std::string_view toString(LatticeWorld world);
/// Parses "3d", "planar" or "3d-open"; throws Error naming the flag and the value otherwise.
LatticeWorld parseLatticeWorld(std::string_view text);

/// Throws Error naming the map and a cube when `map` cannot be a target of `world`: under
/// kPlanar, any cube above z = 0. Every map is a target of k3d.
void validateForWorld(const ShapeMap& map, LatticeWorld world);

/// The world of a run, as a field list (planner/config_fields.hpp): the flag --world of every
/// command that takes it, and the key `world` of its summary.
struct WorldConfig {
  LatticeWorld world = LatticeWorld::k3d;

  template <class Self, class Visitor>
  static void visitFields(Self& self, Visitor& v) {
    v.choice("world", self.world,
             "3d: cubes anywhere above the ground; planar: one layer at z = 0 under a lid, "
             "reached only through the plane (docs/planar.md); 3d-open: 3d with the paper's "
             "rules, every empty cell reachable (no free path asked of hollow shapes)",
             FieldChoice<LatticeWorld>{parseLatticeWorld, [](const LatticeWorld& w) {
                                         return std::string(toString(w));
                                       }});
  }
};

}  // namespace swarmbuild
