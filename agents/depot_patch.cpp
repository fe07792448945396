#include "agents/depot_patch.hpp"

#include "maps/error.hpp"

#include <algorithm>

namespace swarmbuild {

DepotPatch::DepotPatch(Cell door, int depots, SimTime markLife)
    : door_(door), depots_(depots), markLife_(markLife) {
  SWARMBUILD_DEMAND(depots >= 1, "a depot patch needs at least one depot");
  SWARMBUILD_DEMAND(markLife > 0, "a mark must last some time");
}

void DepotPatch::markLeaving(SimTime now, Mark kind) {
  fade(now);
  of(kind).push_back(now);
}

void DepotPatch::markReturn(SimTime now, Mark kind) {
  fade(now);
  if (!of(kind).empty()) of(kind).pop_front();
}

int DepotPatch::marks(SimTime now, Mark kind) const {
  // Marks are in the order they were made: those made after now - markLife still count.
  const std::deque<SimTime>& marks = of(kind);
  const auto live = std::upper_bound(marks.begin(), marks.end(), now - markLife_);
  return static_cast<int>(marks.end() - live);
}

DepotReading DepotPatch::read(const StructureCaches& caches, SimTime now) const {
  DepotReading reading;
  reading.now = now;
  if (const SiteSet* sites = caches.freshest(substrate(), now)) {
    reading.sitesPromoted = static_cast<int>(sites->sites.size());
  }
  reading.robotsOut = marks(now, Mark::kToSite);
  reading.explorersOut = marks(now, Mark::kExploring);
  reading.depots = depots_;
  reading.door = door_;
  reading.noteWrites = noteWrites_;
  // The notes by lease end, latest first: those still running are a prefix.
  const auto live = std::partition_point(byLease_.begin(), byLease_.end(),
                                         [now](const SiteSighting& s) { return s.leaseEnd > now; });
  reading.notes = std::span<const SiteSighting>(byLease_.data(),
                                                static_cast<std::size_t>(live - byLease_.begin()));
  return reading;
}

void DepotPatch::writeNotes(std::span<const SiteSighting> sites, SimTime now) {
  ++noteWrites_;
  for (const SiteSighting& s : sites) {
    auto [it, added] = notes_.try_emplace(s.site, s.leaseEnd);
    if (!added) it->second = std::max(it->second, s.leaseEnd);
  }
  std::erase_if(notes_, [now](const auto& note) { return note.second <= now; });
  byLease_.clear();
  for (const auto& [site, leaseEnd] : notes_) byLease_.push_back({site, leaseEnd});
  std::stable_sort(
      byLease_.begin(), byLease_.end(),
      [](const SiteSighting& a, const SiteSighting& b) { return a.leaseEnd > b.leaseEnd; });
}

void DepotPatch::fade(SimTime now) {
  for (std::deque<SimTime>* marks : {&toSite_, &exploring_}) {
    while (!marks->empty() && marks->front() <= now - markLife_) marks->pop_front();
  }
}

}  // namespace swarmbuild
