#include "planner/rules.hpp"

#include "maps/error.hpp"
#include "planner/sample_cell.hpp"

#include <algorithm>
#include <array>
#include <deque>
#include <limits>
#include <unordered_set>

namespace swarmbuild {

uint8_t occupiedFaceMask(const GridLayout& layout, const CellState* s, int32_t i) {
  unsigned mask = 0;
  for (int d = 0; d < 6; ++d)
    mask |= static_cast<unsigned>(isOccupied(s[i + layout.faceStride(d)])) << d;
  return static_cast<uint8_t>(mask);
}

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

constexpr uint32_t kMaxEpoch = 1u << 13;  // marks are 16 bits: epoch * 8 + owner
constexpr int kBlocked = 7;               // owner of the cell being removed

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

// What the connectivity tests read of a cell, from a grid of states (with face masks or not)
// or from the sampler's packed cells over the stage's states.
struct StateView {
  const GridLayout* layout;
  const CellState* s;
  CellState kind(int32_t i) const { return s[i]; }
  uint32_t occupied(int32_t i) const { return isOccupied(s[i]) ? 1u : 0u; }
  CellState occupant(int32_t i) const { return s[i]; }
  unsigned mask(int32_t i) const { return occupiedFaceMask(*layout, s, i); }
};

struct PackedView {
  const uint8_t* cells;
  const CellState* base;
  // A removed cube is empty; fixed cubes and the ground are never removed.
  CellState kind(int32_t i) const {
    return (cells[i] & sample_cell::kOccupied) != 0 ? base[i] : CellState::kEmpty;
  }
  uint32_t occupied(int32_t i) const { return cells[i] >> 7; }
  // What fills a cell known to be occupied.
  CellState occupant(int32_t i) const { return base[i]; }
  unsigned mask(int32_t i) const { return cells[i] & sample_cell::kMask; }
};

template <class View>
bool locallySafe(const GridLayout& layout, const View& view, int32_t i, uint8_t faceMask) {
  // removalIsTriviallySafe first: neighbours on distinct axes, joined through diagonals.
  if ((faceMask & (faceMask - 1)) == 0) return true;
  if (sample_cell::isInsertable(faceMask)) {
    int32_t offset[3] = {0, 0, 0};
    int m = 0;
    for (unsigned bits = faceMask; bits != 0; bits &= bits - 1) {
      offset[m++] = layout.faceStride(__builtin_ctz(bits));
    }
    auto occupied = [&](int32_t d) { return static_cast<int>(view.occupied(i + d)); };
    const int joins = m == 2 ? 2 * occupied(offset[0] + offset[1])
                             : occupied(offset[0] + offset[1]) + occupied(offset[0] + offset[2]) +
                                   occupied(offset[1] + offset[2]);
    if (joins >= 2) return true;
  }
  uint32_t occupied = 0;
  const std::array<int32_t, 27>& offsets = layout.neighbourhood();
  for (int p = 0; p < 27; ++p) {
    occupied |= view.occupied(i + offsets[p]) << p;
  }
  occupied &= ~(1u << kCentre);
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

}  // namespace

bool removalIsLocallySafe(const GridLayout& layout, const CellState* s, int32_t i) {
  return removalIsLocallySafe(layout, s, i, occupiedFaceMask(layout, s, i));
}

bool removalIsLocallySafe(const GridLayout& layout, const CellState* s, int32_t i,
                          uint8_t faceMask) {
  return locallySafe(layout, StateView{&layout, s}, i, faceMask);
}

ConnectivityChecker::ConnectivityChecker(const GridLayout& layout)
    : layout_(&layout), mark_(layout.size(), 0) {}

bool ConnectivityChecker::removalKeepsConnected(const CellState* s, int32_t i,
                                                int32_t* cutRemaining) {
  const StateView view{layout_, s};
  if (locallySafe(*layout_, view, i, static_cast<uint8_t>(view.mask(i)))) return true;
  return keepsConnected(view, i, cutRemaining, nullptr, nullptr);
}

bool ConnectivityChecker::removalKeepsConnected(const SampleCells& cells, int32_t i,
                                                unsigned* cutFaces,
                                                std::vector<int32_t>* cutCells) {
  // The sampler has tried the diagonals already; the 3x3x3 test rarely succeeds where they
  // fail, and the search below finds local connections within a few cells anyway.
  return keepsConnected(PackedView{cells.cells, cells.base}, i, nullptr, cutFaces, cutCells);
}

template <class View>
bool ConnectivityChecker::keepsConnected(const View& view, int32_t i, int32_t* cutRemaining,
                                         unsigned* cutFaces, std::vector<int32_t>* cutCells) {
  // Sources: the cube neighbours of i. The ground is one more part that every cube at z == 0
  // touches; it never needs searching, it is only met.
  if (++epoch_ == kMaxEpoch) {  // wrapped: clear the marks once every 2^13 searches
    std::fill(mark_.begin(), mark_.end(), 0);
    epoch_ = 1;
  }
  const auto visited = static_cast<uint16_t>(epoch_ << 3);  // this search's marks: | owner
  mark_[i] = static_cast<uint16_t>(visited | kBlocked);     // the removed cube blocks paths
  // Each source searches depth first: a stack of the cells found and not yet expanded
  // (top[src] of them in stack_[src]) and the list of those expanded (done[src] in
  // done_[src]), in buffers kept across searches that grow when full. Once a part's stacks
  // are empty, its lists hold the whole part.
  std::array<int32_t*, 6> stack{};
  std::array<int32_t*, 6> done{};
  std::array<std::size_t, 6> top{}, expanded{};
  std::array<int, 6> sourceFace{};
  int sources = 0;
  for (int f = 0; f < 6; ++f) {
    const int32_t n = i + layout_->faceStride(f);
    if (!isCube(view.kind(n))) continue;
    sourceFace[static_cast<std::size_t>(sources)] = f;
    for (auto* buffer : {&stack_[sources], &done_[sources]}) {
      if (buffer->size() < 64) buffer->resize(64);
    }
    stack[sources] = stack_[sources].data();
    done[sources] = done_[sources].data();
    stack[sources][0] = n;
    top[sources] = 1;
    mark_[n] = static_cast<uint16_t>(visited | sources);
    ++sources;
  }
  const bool onGround = view.kind(i + layout_->faceStride(5)) == CellState::kGround;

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
  // Returns true when a and b were in different parts.
  auto unite = [&](int a, int b) {
    a = find(a);
    b = find(b);
    if (a == b) return false;
    parent[a] = b;
    return true;
  };

  // Round robin: expand one cell of each live source in turn, so the cost is bounded by the
  // smaller part when the removal does disconnect (the paper's Fig. 2(c) worst case). The
  // joined and exhausted tests run only when a merge or an empty stack can change them.
  //
  // Depth first, downwards first: a search that heads for the ground meets it, or the other
  // searches on their way down, in far fewer cells than a breadth-first one on tall
  // tunnelled shapes (40 % of the cells on the sponge). So the face below is pushed last, and
  // popped first; the face above first.
  //
  // A cell's six faces are handled without a branch on what they hold (the branches would
  // be mispredicted about every other face): every neighbour's mark is rewritten, as it was
  // unless it is a cube new to the searches, and every neighbour is written to the stack,
  // whose top moves on only for a new cube. Only meeting another search is a branch, and a
  // rare one. The ground is met only below a cube of the grid's second layer (z == 0), and
  // only that face can reach a ground cell, the grid's first layer.
  const std::array<int32_t, 6> face = layout_->faceStrides();
  const int32_t groundEnd = layout_->faceStride(4);  // cells of the ground layer
  bool merged = true;
  while (true) {
    if (merged && joined()) return true;
    merged = false;
    bool drained = false;
    for (int src = 0; src < sources; ++src) {
      const auto s = static_cast<std::size_t>(src);
      if (top[s] == 0) continue;
      const int32_t c = stack[s][--top[s]];
      ++searched_;
      if (top[s] + 6 > stack_[s].size()) [[unlikely]] {
        stack_[s].resize(2 * stack_[s].size());
        stack[s] = stack_[s].data();
      }
      if (expanded[s] == done_[s].size()) [[unlikely]] {
        done_[s].resize(2 * done_[s].size());
        done[s] = done_[s].data();
      }
      done[s][expanded[s]++] = c;
      const unsigned mask = view.mask(c);
      if (c < 2 * groundEnd) merged |= unite(src, kGround);  // a cube on the ground
      const auto mine = static_cast<uint16_t>(visited | src);
      int32_t* st = stack[s];
      std::size_t t = top[s];
      unsigned meets = 0;  // bit d: the cube in direction d is another search's
      // Bitwise, not logical, operators throughout, so that nothing becomes a branch.
      const auto expand = [&](int d, unsigned cube) {
        const int32_t n = c + face[static_cast<std::size_t>(d)];
        const unsigned mark = mark_[n];
        const unsigned seen = static_cast<unsigned>((mark & ~7u) == visited);
        const unsigned fresh = cube & (seen ^ 1u);
        mark_[n] = fresh != 0 ? mine : static_cast<uint16_t>(mark);
        st[t] = n;
        t += fresh;
        // Another search's cell, or the removed cube (owner kBlocked, next to every source):
        // told apart below.
        meets |= (cube & seen & static_cast<unsigned>(mark != mine)) << d;
      };
      // kFaceOffsets order: +x, -x, +y, -y, +z, -z.
      expand(4, mask >> 4 & 1u);
      expand(0, mask & 1u);
      expand(1, mask >> 1 & 1u);
      expand(2, mask >> 2 & 1u);
      expand(3, mask >> 3 & 1u);
      expand(5, mask >> 5 & static_cast<unsigned>(c >= 2 * groundEnd));
      top[s] = t;
      for (; meets != 0; meets &= meets - 1) {
        const int32_t n = c + face[static_cast<std::size_t>(__builtin_ctz(meets))];
        const auto owner = static_cast<int>(mark_[n] & 7u);
        if (owner != kBlocked) merged |= unite(src, owner);
      }
      drained |= top[s] == 0;
    }
    if (!drained) continue;
    if (merged && joined()) return true;
    // A part none of whose searches can grow has been explored whole: unless it met the
    // ground, it is cut off from it (and, not being joined, from the other parts).
    for (int src = 0; src < sources; ++src) {
      const int root = find(src);
      if (root == find(kGround)) continue;
      bool alive = false;
      for (int other = 0; other < sources; ++other) {
        if (find(other) == root && top[static_cast<std::size_t>(other)] > 0) {
          alive = true;
        }
      }
      if (alive) continue;
      if (cutFaces) {
        *cutFaces = 0;
        for (int other = 0; other < sources; ++other) {
          if (find(other) == root) *cutFaces |= 1u << sourceFace[static_cast<std::size_t>(other)];
        }
      }
      if (cutRemaining || cutCells) {
        // The cut-off part: every cell its searches visited. Its remaining cubes must all go
        // before i can be removed; with a fixed cube in it, never.
        int64_t cubes = 0;
        bool fixed = false;
        for (int other = 0; other < sources; ++other) {
          if (find(other) != root) continue;
          const auto o = static_cast<std::size_t>(other);
          cubes += static_cast<int64_t>(expanded[o]);
          for (std::size_t k = 0; k < expanded[o]; ++k) {
            fixed |= view.occupant(done[o][k]) == CellState::kFixed;
          }
        }
        if (cutRemaining) {
          *cutRemaining = fixed ? std::numeric_limits<int32_t>::max() : static_cast<int32_t>(cubes);
        }
        if (cutCells && !fixed) {
          for (int other = 0; other < sources; ++other) {
            if (find(other) != root) continue;
            const auto o = static_cast<std::size_t>(other);
            cutCells->insert(cutCells->end(), done[o], done[o] + expanded[o]);
          }
        }
      }
      return false;
    }
  }
}

namespace {

// The planar world's reachable cells: the plane z == 0 is the grid's second layer, indices
// [faceStride(4), 2 faceStride(4)); its margin ring is the plane's exterior. Only the four
// in-plane moves are taken, so no index leaves the plane.
void computeReachableInPlane(const GridLayout& layout, const CellState* s,
                             std::vector<uint8_t>& reachable) {
  reachable.assign(layout.size(), 0);
  const int32_t begin = layout.faceStride(4);
  const int32_t end = 2 * begin;
  std::vector<int32_t> queue;
  for (int32_t i = begin; i < end; ++i) {
    if (layout.isExterior(i)) reachable[i] = 1;
  }
  for (int32_t i = begin; i < end; ++i) {
    if (reachable[i] || s[i] != CellState::kEmpty) continue;
    for (int d = 0; d < 4; ++d) {
      if (layout.isExterior(i + layout.faceStride(d))) {
        reachable[i] = 1;
        queue.push_back(i);
        break;
      }
    }
  }
  for (std::size_t h = 0; h < queue.size(); ++h) {
    for (int d = 0; d < 4; ++d) {
      const int32_t n = queue[h] + layout.faceStride(d);
      if (!reachable[n] && s[n] == CellState::kEmpty) {
        reachable[n] = 1;
        queue.push_back(n);
      }
    }
  }
}

}  // namespace

void computeReachable(const GridLayout& layout, const CellState* s, std::vector<uint8_t>& reachable,
                      LatticeWorld world) {
  if (world == LatticeWorld::kPlanar) {
    computeReachableInPlane(layout, s, reachable);
    return;
  }
  reachable.assign(layout.size(), 0);
  if (world == LatticeWorld::k3dOpen) {
    // The paper's rules: no free path is asked for, so every empty cell is reachable.
    for (int32_t i = 0; i < layout.size(); ++i) {
      reachable[i] = layout.isExterior(i) || s[i] == CellState::kEmpty ? 1 : 0;
    }
    return;
  }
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
                            bool remainingIsEmpty, LatticeWorld world) {
  if (layout.isExterior(i) || world == LatticeWorld::k3dOpen) return true;
  auto free = [&](CellState st) {
    return st == CellState::kEmpty || (remainingIsEmpty && st == CellState::kRemaining);
  };
  // The planar world moves in the plane alone: the first four faces (+x, -x, +y, -y).
  const std::size_t moves = world == LatticeWorld::kPlanar ? 4 : 6;
  const std::array<int32_t, 6>& faces = layout.faceStrides();
  // A straight line of free cells to the exterior is a path: on a structure's surface the way
  // up is almost always one, found in O(box side) instead of a search of the space around.
  for (std::size_t f = 0; f < moves; ++f) {
    for (int32_t n = i + faces[f]; free(s[n]); n += faces[f]) {
      if (layout.isExterior(n)) return true;
    }
  }
  std::unordered_set<int32_t> seen = {i};
  std::deque<int32_t> queue = {i};
  while (!queue.empty()) {
    const int32_t c = queue.front();
    queue.pop_front();
    for (std::size_t f = 0; f < moves; ++f) {
      const int32_t d = faces[f];
      const int32_t n = c + d;
      if (!free(s[n]) || !seen.insert(n).second) continue;
      if (layout.isExterior(n)) return true;
      queue.push_back(n);
    }
  }
  return false;
}

}  // namespace swarmbuild
