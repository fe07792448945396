#pragma once
// A reference implementation of Algorithm 1, kept in the tests as an oracle for the fast
// sampler: every step recomputes the whole set of removable cubes from scratch with the
// reference rules (reference_rules.hpp: sets, plain breadth-first searches) and draws one
// uniformly. No incremental state, no local tests, no caches. O(n^3) per sample: medium
// shapes only.

#include "planner/random.hpp"
#include "tests/support/reference_rules.hpp"

#include <optional>
#include <vector>

namespace swarmbuild::reference {

/// One disassembly of `target` in `world` with `fixed` cubes never removed; returns the cube
/// removed last (assembled first), or nullopt if stuck.
inline std::optional<Cell> sampleFirstPlacement(const ShapeMap& target, const CellSet& fixed,
                                                Rng& rng, LatticeWorld world = LatticeWorld::k3d) {
  CellSet present(target.cells().begin(), target.cells().end());
  std::vector<Cell> remaining;
  for (const Cell& c : target.cells()) {
    if (!fixed.count(c)) remaining.push_back(c);
  }
  Cell last;
  while (!remaining.empty()) {
    std::vector<std::size_t> removableIndex;
    for (std::size_t i = 0; i < remaining.size(); ++i) {
      if (removable(present, remaining[i], target.bounds(), world)) removableIndex.push_back(i);
    }
    if (removableIndex.empty()) return std::nullopt;
    const std::size_t pick = removableIndex[rng.uniformBelow(removableIndex.size())];
    last = remaining[pick];
    present.erase(last);
    remaining.erase(remaining.begin() + static_cast<long>(pick));
  }
  return last;
}

}  // namespace swarmbuild::reference
