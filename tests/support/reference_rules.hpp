#pragma once
// A straightforward reference implementation of the lattice rules (DESIGN.md section 1), kept
// in the tests as an oracle for the fast grid code: sets of cells, plain breadth-first
// searches, no incremental state. Slow on purpose; small shapes only. Every rule that depends
// on the world takes it (DESIGN.md section 1b: the planar world reaches cells through the plane
// z == 0 alone), 3-D by default.

#include "maps/cell.hpp"
#include "maps/shape_map.hpp"
#include "planner/lattice_world.hpp"

#include <Eigen/Geometry>

#include <cstdint>
#include <deque>
#include <map>
#include <set>
#include <vector>

namespace swarmbuild::reference {

using CellSet = std::set<Cell>;

inline bool occupied(const CellSet& present, Cell c) { return c.z < 0 || present.count(c) > 0; }

inline int occupiedFaces(const CellSet& present, Cell c) {
  int k = 0;
  for (const Cell& d : kFaceOffsets) k += occupied(present, c + d) ? 1 : 0;
  return k;
}

inline bool insertable(const CellSet& present, Cell c) {
  for (int a = 0; a < 3; ++a) {
    if (occupied(present, c + kFaceOffsets[2 * a]) &&
        occupied(present, c + kFaceOffsets[2 * a + 1]))
      return false;
  }
  return true;
}

/// The cubes of `present` that do not reach the ground (z == -1) through face-adjacent cubes.
inline CellSet cutOff(const CellSet& present) {
  CellSet seen;
  std::deque<Cell> queue;
  for (const Cell& c : present) {
    if (c.z == 0) {
      seen.insert(c);
      queue.push_back(c);
    }
  }
  while (!queue.empty()) {
    const Cell c = queue.front();
    queue.pop_front();
    for (const Cell& d : kFaceOffsets) {
      const Cell n = c + d;
      if (present.count(n) && seen.insert(n).second) queue.push_back(n);
    }
  }
  CellSet cut;
  for (const Cell& c : present) {
    if (!seen.count(c)) cut.insert(c);
  }
  return cut;
}

/// Every cube of `present` reaches the ground through face-adjacent cubes.
inline bool connected(const CellSet& present) { return cutOff(present).empty(); }

/// A free path of empty cells (z >= 0; in the planar world z == 0) from c to outside `box`
/// (the target's bounding box).
inline bool reachable(const CellSet& present, Cell c, const Eigen::AlignedBox3i& box,
                      LatticeWorld world = LatticeWorld::k3d) {
  const bool planar = world == LatticeWorld::kPlanar;
  CellSet seen = {c};
  std::deque<Cell> queue = {c};
  while (!queue.empty()) {
    const Cell x = queue.front();
    queue.pop_front();
    if (!box.contains(toVector(x))) return true;
    for (const Cell& d : kFaceOffsets) {
      const Cell n = x + d;
      const bool inWorld = planar ? n.z == 0 : n.z >= 0;
      if (inWorld && !present.count(n) && seen.insert(n).second) queue.push_back(n);
    }
  }
  return false;
}

/// Removable during disassembly: c is a remaining cube that could be assembled last onto
/// `present` minus c (insertable, supported, reachable) and whose removal keeps all connected.
inline bool removable(const CellSet& present, Cell c, const Eigen::AlignedBox3i& box,
                      LatticeWorld world = LatticeWorld::k3d) {
  CellSet rest = present;
  rest.erase(c);
  return insertable(rest, c) && occupiedFaces(rest, c) >= 1 && connected(rest) &&
         reachable(rest, c, box, world);
}

/// Legal placement of c onto the built cubes `built`, for target `target`.
inline bool legalPlacement(const CellSet& built, const ShapeMap& target, Cell c,
                           LatticeWorld world = LatticeWorld::k3d) {
  return target.contains(c) && !built.count(c) && insertable(built, c) &&
         occupiedFaces(built, c) >= 1 && reachable(built, c, target.bounds(), world);
}

/// Replays a run's deposits in order onto nothing built, checking each with legalPlacement:
/// the number of illegal ones. `Deposit` is anything with a `cell` (DepositRecord of the
/// asynchronous model and the swarm), so that the oracle needs no world headers.
template <typename Deposit>
int illegalPlacements(const ShapeMap& target, const std::vector<Deposit>& deposits,
                      LatticeWorld world = LatticeWorld::k3d) {
  CellSet built;
  int illegal = 0;
  for (const Deposit& p : deposits) {
    if (!legalPlacement(built, target, p.cell, world)) ++illegal;
    built.insert(p.cell);
  }
  return illegal;
}

/// Replays `order` onto the cubes `built` of `target`, checking each placement with
/// legalPlacement in `world`: the number of illegal ones, plus one if the order does not
/// complete the target (a sampled assembly sequence must).
inline int illegalInOrder(const ShapeMap& target, const std::vector<Cell>& built,
                          const std::vector<Cell>& order, LatticeWorld world = LatticeWorld::k3d) {
  CellSet present(built.begin(), built.end());
  int illegal = 0;
  for (const Cell& c : order) {
    if (!legalPlacement(present, target, c, world)) ++illegal;
    present.insert(c);
  }
  if (present.size() != target.size()) ++illegal;
  return illegal;
}

/// The exact probability that each remaining cube is assembled first (removed last) when every
/// disassembly step removes a cube uniformly among the removable remaining ones, with `fixed`
/// cubes never removed. Also gives the probability of getting stuck (key: none). Enumerates
/// every removal order with memoisation over subsets: remaining.size() <= ~14.
/// `weight` biases the removal choice (1 everywhere for the specified distribution).
template <typename Weight>
std::map<Cell, double> exactFirstPlacement(const ShapeMap& target, const CellSet& fixed,
                                           Weight weight, double* stuckProbability = nullptr,
                                           LatticeWorld world = LatticeWorld::k3d) {
  std::vector<Cell> remaining;
  for (const Cell& c : target.cells()) {
    if (!fixed.count(c)) remaining.push_back(c);
  }
  const std::size_t n = remaining.size();
  // memo[mask] = distribution over the last removed cube (index n: stuck).
  std::map<uint32_t, std::vector<double>> memo;
  auto solve = [&](auto&& self, uint32_t mask) -> const std::vector<double>& {
    auto it = memo.find(mask);
    if (it != memo.end()) return it->second;
    std::vector<double> dist(n + 1, 0.0);
    CellSet present = fixed;
    for (std::size_t i = 0; i < n; ++i) {
      if (mask >> i & 1u) present.insert(remaining[i]);
    }
    std::vector<std::size_t> options;
    double total = 0;
    for (std::size_t i = 0; i < n; ++i) {
      if ((mask >> i & 1u) && removable(present, remaining[i], target.bounds(), world)) {
        options.push_back(i);
        total += weight(remaining[i]);
      }
    }
    if (options.empty()) {
      dist[n] = 1.0;
    } else {
      for (std::size_t i : options) {
        const uint32_t next = mask & ~(1u << i);
        const double p = weight(remaining[i]) / total;
        if (next == 0) {
          dist[i] += p;
        } else {
          const std::vector<double>& sub = self(self, next);
          for (std::size_t j = 0; j <= n; ++j) dist[j] += p * sub[j];
        }
      }
    }
    return memo.emplace(mask, std::move(dist)).first->second;
  };
  const std::vector<double>& dist = solve(solve, (n == 32 ? 0u : (1u << n)) - 1u);
  std::map<Cell, double> out;
  for (std::size_t i = 0; i < n; ++i) {
    if (dist[i] > 0) out[remaining[i]] = dist[i];
  }
  if (stuckProbability) *stuckProbability = dist[n];
  return out;
}

}  // namespace swarmbuild::reference
