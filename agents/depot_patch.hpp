#pragma once

#include "agents/robot_controller.hpp"
#include "agents/structure_caches.hpp"
#include "maps/cell.hpp"
#include "planner/sim_time.hpp"

#include <deque>
#include <map>
#include <span>
#include <vector>

namespace swarmbuild {

/// The patch of substrate at a depot's door, and the marks robots leave in it (stigmergy, as
/// TERMES' robots read marks in the structure they climb). A robot that leaves the depot with a
/// cube makes a mark of one of two kinds: it knows a site to head for, or it goes to look for one;
/// a robot that comes back into the depot rubs out the oldest mark of the kind it made.
/// A mark fades `markLife` after it was made, so that a robot that failed, or came back through
/// another depot, stops counting. The patch's ground cell holds a cache like every ground cell
/// of the work area. A robot in the depot reads this patch and nothing else (read()). Not thread
/// safe.
class DepotPatch {
 public:
  /// `door`: the depot's cell on the work area's rim (z == 0); `depots`: how many were laid out
  /// (at least 1), a constant written on every patch when the depots were laid out.
  DepotPatch(Cell door, int depots, SimTime markLife);

  Cell door() const { return door_; }
  /// The depot opens a new door on the rim, its old one held for good by a failed robot. The
  /// patch is the depot's own substrate along its stretch of rim: it moves with the door, and
  /// keeps its marks and notes.
  void moveDoor(Cell door) { door_ = door; }
  /// The ground cell under the door, whose cache the robot reads.
  Cell substrate() const { return {door_.x, door_.y, -1}; }

  enum class Mark { kToSite, kExploring };
  /// A robot leaves with a cube at `now` (times never decrease from call to call).
  void markLeaving(SimTime now, Mark kind);
  /// A robot comes back into the depot at `now`: the oldest mark of `kind` not faded is rubbed
  /// out.
  void markReturn(SimTime now, Mark kind);
  /// Marks of `kind` not faded at `now`.
  int marks(SimTime now, Mark kind) const;
  /// A robot back from a trip writes the sites it remembers (a later lease end renews a note);
  /// notes whose lease has ended are wiped.
  void writeNotes(std::span<const SiteSighting> sites, SimTime now);

  /// What a robot in this depot reads at `now`: the newest site set the substrate's cache holds
  /// (its site count), the marks, the number of depots, the notes and how often they were
  /// written.
  DepotReading read(const StructureCaches& caches, SimTime now) const;

 private:
  void fade(SimTime now);
  std::deque<SimTime>& of(Mark kind) { return kind == Mark::kToSite ? toSite_ : exploring_; }
  const std::deque<SimTime>& of(Mark kind) const {
    return kind == Mark::kToSite ? toSite_ : exploring_;
  }

  Cell door_;
  int depots_;
  SimTime markLife_;
  std::deque<SimTime> toSite_;         // when each mark was made, oldest first
  std::deque<SimTime> exploring_;      // the same for robots that went to look for a site
  std::map<Cell, SimTime> notes_;      // site -> lease end
  std::vector<SiteSighting> byLease_;  // the notes, latest lease end first (what read() shows)
  uint64_t noteWrites_ = 0;            // calls of writeNotes
};

}  // namespace swarmbuild
