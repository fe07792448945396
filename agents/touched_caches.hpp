#pragma once

#include "agents/climbable_space.hpp"
#include "agents/robot_controller.hpp"
#include "agents/structure_caches.hpp"
#include "maps/cell.hpp"
#include "planner/sim_time.hpp"
#include "world/bus/messages.hpp"

#include <vector>

namespace swarmbuild {

/// The promotion-site caches a robot reads (DESIGN.md section 4): those of the cubes and ground
/// cells among the 26 neighbours of the cell it stands in, which is what makes the cell
/// climbable, so a robot on the lattice always touches one. Reads `space` and `caches` as they
/// are at each call; both must outlive it. Not thread safe.
class TouchedCaches {
 public:
  TouchedCaches(const ClimbableSpace& space, const StructureCaches& caches)
      : space_(&space), caches_(&caches) {}

  /// The cache holders a robot at `cell` touches, in (z, y, x) order.
  std::vector<Cell> holders(Cell cell) const;

  /// What a robot at `cell` reads at `now`: every site of each distinct set its caches hold
  /// that one of the caches holding that set keeps (within its radius), with the set's lease
  /// end. In holder order, then the set's site order.
  std::vector<SiteSighting> sightings(Cell cell, SimTime now) const;

  /// The newest set (highest epoch; the first holder of it in holder order) a touched cache
  /// holds at `now`, and that cache: the one that decides whether a robot at `cell` may deposit.
  struct Freshest {
    const SiteSet* sites = nullptr;  ///< Null when no touched cache holds a set now.
    Cell holder;
  };
  Freshest freshest(Cell cell, SimTime now) const;

 private:
  const ClimbableSpace* space_;
  const StructureCaches* caches_;
};

}  // namespace swarmbuild
