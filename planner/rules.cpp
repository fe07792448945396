#include "planner/rules.hpp"

#include "maps/error.hpp"

#include <algorithm>
#include <array>
#include <deque>
#include <unordered_set>

namespace swarmbuild {

int occupiedFaces(const GridLayout& layout, const CellState* s, int32_t i) {
  int k = 0;
  for (int32_t d : layout.faceStrides()) k += isOccupied(s[i + d]) ? 1 : 0;
  return k;
}

bool isInsertable(const GridLayout& layout, const CellState* s, int32_t i) {
  for (int a = 0; a < 3; ++a) {
    if (isOccupied(s[i + layout.faceStride(2 * a)]) &&
        isOccupied(s[i + layout.faceStride(2 * a + 1)])) {
      return false;
    }
  }
  return true;
}

namespace {

// Positions in the 3x3x3 neighbourhood are p = (dx+1) + 3 (dy+1) + 9 (dz+1); 13 is the centre.
constexpr int kCentre = 13;

struct LocalTables {
  std::array<uint32_t, 27> faceAdjacent{};  // mask of face neighbours of p inside the 3x3x3
  uint32_t centreFaces = 0;                 // mask of the centre's six face neighbours
};

constexpr LocalTables makeLocalTables() {
  LocalTables t;
  for (int p = 0; p < 27; ++p) {
    const int x = p % 3, y = (p / 3) % 3, z = p / 9;
    const int c[3] = {x, y, z};
    for (int a = 0; a < 3; ++a) {
      for (int delta = -1; delta <= 1; delta += 2) {
        int q[3] = {c[0], c[1], c[2]};
        q[a] += delta;
        if (q[a] < 0 || q[a] > 2) continue;
        const int qp = q[0] + 3 * q[1] + 9 * q[2];
        if (qp == kCentre) continue;  // paths may not pass through the removed cube
        t.faceAdjacent[p] |= 1u << qp;
      }
    }
  }
  t.centreFaces = (1u << 12) | (1u << 14) | (1u << 10) | (1u << 16) | (1u << 4) | (1u << 22);
  return t;
}

constexpr LocalTables kLocal = makeLocalTables();

}  // namespace

bool removalIsLocallySafe(const GridLayout& layout, const CellState* s, int32_t i) {
  uint32_t occupied = 0;
  for (int dz = -1, p = 0; dz <= 1; ++dz) {
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx, ++p) {
        if (p != kCentre && isOccupied(s[i + layout.stride(dx, dy, dz)])) occupied |= 1u << p;
      }
    }
  }
  const uint32_t faces = occupied & kLocal.centreFaces;
  if ((faces & (faces - 1)) == 0) return true;  // zero or one neighbour: nothing to split
  uint32_t reached = faces & (~faces + 1);      // start from the lowest face neighbour
  uint32_t frontier = reached;
  while (frontier != 0) {
    uint32_t next = 0;
    for (uint32_t f = frontier; f != 0; f &= f - 1) {
      next |= kLocal.faceAdjacent[__builtin_ctz(f)];
    }
    frontier = next & occupied & ~reached;
    reached |= frontier;
    if ((faces & ~reached) == 0) return true;
  }
  return false;
}

ConnectivityChecker::ConnectivityChecker(const GridLayout& layout)
    : layout_(&layout), stamp_(layout.size(), 0), owner_(layout.size(), 0) {}

bool ConnectivityChecker::removalKeepsConnected(const CellState* s, int32_t i) {
  if (removalIsLocallySafe(*layout_, s, i)) return true;

  // Sources: the cube neighbours of i. The ground is one more part that every cube at z == 0
  // touches; it never needs searching, it is only met.
  if (++epoch_ == 0) {  // wrapped: clear the stamps once every 2^32 searches
    std::fill(stamp_.begin(), stamp_.end(), 0);
    epoch_ = 1;
  }
  stamp_[i] = epoch_;  // the removed cube blocks every path
  owner_[i] = 0xFF;
  int sources = 0;
  for (int32_t d : layout_->faceStrides()) {
    const int32_t n = i + d;
    if (!isCube(s[n])) continue;
    queue_[sources].clear();
    queue_[sources].push_back(n);
    stamp_[n] = epoch_;
    owner_[n] = static_cast<uint8_t>(sources);
    ++sources;
  }
  const bool onGround = s[i + layout_->faceStride(5)] == CellState::kGround;

  // Union-find over the sources and the ground (index kGround), which every z == 0 cube
  // touches.
  constexpr int kGround = 6;
  std::array<int, 7> parent = {0, 1, 2, 3, 4, 5, 6};
  auto find = [&](int a) {
    while (parent[a] != a) a = parent[a];
    return a;
  };
  // Done when every source is joined with the others and, if i stands on the ground, with it.
  auto joined = [&] {
    const int root = onGround ? find(kGround) : find(0);
    for (int src = 0; src < sources; ++src) {
      if (find(src) != root) return false;
    }
    return true;
  };
  auto unite = [&](int a, int b) { parent[find(a)] = find(b); };

  std::array<std::size_t, 6> head = {0, 0, 0, 0, 0, 0};
  // Round robin: expand one cell of each live source in turn, so the cost is bounded by the
  // smaller part when the removal does disconnect (the paper's Fig. 2(c) worst case).
  while (!joined()) {
    for (int src = 0; src < sources; ++src) {
      if (head[src] == queue_[src].size()) continue;
      const int32_t c = queue_[src][head[src]++];
      ++searched_;
      for (int32_t d : layout_->faceStrides()) {
        const int32_t n = c + d;
        const CellState st = s[n];
        if (st == CellState::kGround) {
          unite(src, kGround);
        } else if (isCube(st)) {
          if (stamp_[n] != epoch_) {
            stamp_[n] = epoch_;
            owner_[n] = static_cast<uint8_t>(src);
            queue_[src].push_back(n);
          } else if (owner_[n] != 0xFF) {
            unite(src, owner_[n]);
          }
        }
      }
    }
    // A part none of whose searches can grow has been explored whole: unless it met the
    // ground, it is cut off from it (and, not being joined, from the other parts).
    for (int src = 0; src < sources; ++src) {
      const int root = find(src);
      if (root == find(kGround)) continue;
      bool alive = false;
      for (int other = 0; other < sources; ++other) {
        if (find(other) == root && head[other] < queue_[other].size()) alive = true;
      }
      if (!alive) return false;
    }
  }
  return true;
}

void computeReachable(const GridLayout& layout, const CellState* s,
                      std::vector<uint8_t>& reachable) {
  reachable.assign(layout.size(), 0);
  std::vector<int32_t> queue;
  for (int32_t i = 0; i < layout.size(); ++i) {
    if (layout.isExterior(i)) reachable[i] = 1;
  }
  // Seed with the box cells next to the exterior, then flood inwards; exterior cells are never
  // expanded, so no index leaves the grid.
  for (int32_t i = 0; i < layout.size(); ++i) {
    if (reachable[i] || s[i] != CellState::kEmpty) continue;
    for (int32_t d : layout.faceStrides()) {
      const int32_t n = i + d;
      if (n >= 0 && n < layout.size() && layout.isExterior(n)) {
        reachable[i] = 1;
        queue.push_back(i);
        break;
      }
    }
  }
  for (std::size_t h = 0; h < queue.size(); ++h) {
    for (int32_t d : layout.faceStrides()) {
      const int32_t n = queue[h] + d;
      if (!reachable[n] && s[n] == CellState::kEmpty) {
        reachable[n] = 1;
        queue.push_back(n);
      }
    }
  }
}

bool isReachableFromOutside(const GridLayout& layout, const CellState* s, int32_t i,
                            bool remainingIsEmpty) {
  if (layout.isExterior(i)) return true;
  auto free = [&](CellState st) {
    return st == CellState::kEmpty || (remainingIsEmpty && st == CellState::kRemaining);
  };
  std::unordered_set<int32_t> seen = {i};
  std::deque<int32_t> queue = {i};
  while (!queue.empty()) {
    const int32_t c = queue.front();
    queue.pop_front();
    for (int32_t d : layout.faceStrides()) {
      const int32_t n = c + d;
      if (!free(s[n]) || !seen.insert(n).second) continue;
      if (layout.isExterior(n)) return true;
      queue.push_back(n);
    }
  }
  return false;
}

}  // namespace swarmbuild
