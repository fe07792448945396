#include "planner/wide_local_test.hpp"

#include <algorithm>
#include <cstring>

namespace swarmbuild {
namespace {

__extension__ using Bits = unsigned __int128;

// Bit of box cell (dx, dy, dz), each in [-2, 2].
constexpr int bit(int dx, int dy, int dz) { return (dx + 2) + 5 * (dy + 2) + 25 * (dz + 2); }

struct Masks {
  Bits notAt[6];  // cells that may move in direction d (kFaceOffsets order) without leaving
  Bits shell;     // cells on the box's faces
  Bits layer[5];  // cells of each dz + 2
};

constexpr Masks makeMasks() {
  Masks m{};
  for (int dz = -2; dz <= 2; ++dz) {
    for (int dy = -2; dy <= 2; ++dy) {
      for (int dx = -2; dx <= 2; ++dx) {
        const Bits b = static_cast<Bits>(1) << bit(dx, dy, dz);
        if (dx == -2 || dx == 2 || dy == -2 || dy == 2 || dz == -2 || dz == 2) m.shell |= b;
        m.layer[dz + 2] |= b;
        if (dx < 2) m.notAt[0] |= b;
        if (dx > -2) m.notAt[1] |= b;
        if (dy < 2) m.notAt[2] |= b;
        if (dy > -2) m.notAt[3] |= b;
        if (dz < 2) m.notAt[4] |= b;
        if (dz > -2) m.notAt[5] |= b;
      }
    }
  }
  return m;
}

constexpr Masks kMasks = makeMasks();

// The five cells of a row as five bits: the occupied bit (bit 7) of bytes 0-4 of `w`, gathered
// by one multiplication (every product bit lands on its own position: no carries).
inline unsigned rowBits(uint64_t w) {
  return static_cast<unsigned>(((w & 0x8080808080ULL) * 0x0002040810204081ULL) >> 56) & 0x1Fu;
}

}  // namespace

WideLocalTest::WideLocalTest(const GridLayout& layout) : size_(layout.size()) {
  for (int dz = -2; dz <= 2; ++dz) {
    for (int dy = -2; dy <= 2; ++dy) {
      rowStart_[static_cast<std::size_t>((dy + 2) + 5 * (dz + 2))] = layout.stride(-2, dy, dz);
    }
  }
  for (int d = 0; d < 6; ++d) {
    const Cell o = kFaceOffsets[static_cast<std::size_t>(d)];
    sourceBit_[static_cast<std::size_t>(d)] = bit(o.x, o.y, o.z);
  }
  for (int b = 0; b < 125; ++b) {
    offset_[static_cast<std::size_t>(b)] = layout.stride(b % 5 - 2, b / 5 % 5 - 2, b / 25 - 2);
  }
  // How many cells the grid has beyond each cell on each side, capped at 3 (meaning "more than
  // the box needs"): -x, +x, -y, +y, -z, +z in two bits each.
  room_.assign(static_cast<std::size_t>(size_), 0);
  const Cell lo = layout.cell(0), hi = layout.cell(size_ - 1);
  for (int32_t i = 0; i < size_; ++i) {
    const Cell c = layout.cell(i);
    const int sides[6] = {c.x - lo.x, hi.x - c.x, c.y - lo.y, hi.y - c.y, c.z - lo.z, hi.z - c.z};
    unsigned room = 0;
    for (int s = 0; s < 6; ++s) room |= static_cast<unsigned>(std::min(sides[s], 3)) << (2 * s);
    room_[static_cast<std::size_t>(i)] = static_cast<uint16_t>(room);
  }
}

WideLocalTest::Verdict WideLocalTest::test(const uint8_t* cells, int32_t i, unsigned faceMask,
                                           std::vector<int32_t>* cut) const {
  const unsigned room = room_[static_cast<std::size_t>(i)];
  auto side = [&](int s) { return std::min(static_cast<int>(room >> (2 * s) & 3u), 2); };
  const int xlo = side(0), xhi = side(1), ylo = side(2), yhi = side(3), zlo = side(4),
            zhi = side(5);
  const int below = static_cast<int>(room >> 8 & 3u);  // layers down to the ground, 3: more
  // Columns dx in [-xlo, xhi] of every row are in the grid.
  const unsigned columns = (0x1Fu >> (2 - xlo) << (2 - xlo)) & (0x1Fu >> (2 - xhi));
  auto load = [&](int r) {
    const int32_t start = i + rowStart_[static_cast<std::size_t>(r)];
    uint64_t w = 0;
    if (start >= 0 && start + 8 <= size_) [[likely]] {
      std::memcpy(&w, cells + start, 8);
    } else {
      for (int k = 0; k < 5; ++k) {
        if (start + k >= 0 && start + k < size_) {
          w |= static_cast<uint64_t>(cells[start + k]) << (8 * k);
        }
      }
    }
    return static_cast<Bits>(rowBits(w) & columns) << (5 * r);
  };
  Bits occupied = 0;
  if (ylo == 2 && yhi == 2 && zlo == 2 && zhi == 2) {
    // Every row in the grid, the usual case: unrolled, with constant shifts.
#pragma GCC unroll 25
    for (int r = 0; r < 25; ++r) occupied |= load(r);
  } else {
    for (int dz = -zlo; dz <= zhi; ++dz) {
      for (int dy = -ylo; dy <= yhi; ++dy) occupied |= load((dy + 2) + 5 * (dz + 2));
    }
  }
  occupied &= ~(static_cast<Bits>(1) << bit(0, 0, 0));
  Bits targets = 0;
  for (unsigned bits = faceMask; bits != 0; bits &= bits - 1) {
    targets |= static_cast<Bits>(1) << sourceBit_[static_cast<std::size_t>(__builtin_ctz(bits))];
  }
  // The grid's bottom layer is the ground: a flood that meets it is not cut off.
  const Bits ground = below <= 2 ? kMasks.layer[2 - below] : 0;
  // Each source's part, flooded whole within the box: joined when one part holds every
  // source or every part meets the ground (which is one piece); cut off when a part stays off
  // the box's shell and off the ground.
  bool allGrounded = true;
  for (Bits pending = targets; pending != 0;) {
    Bits reached = pending & (~pending + 1);
    for (;;) {
      const Bits grown =
          (reached | (reached & kMasks.notAt[0]) << 1 | (reached & kMasks.notAt[1]) >> 1 |
           (reached & kMasks.notAt[2]) << 5 | (reached & kMasks.notAt[3]) >> 5 |
           (reached & kMasks.notAt[4]) << 25 | (reached & kMasks.notAt[5]) >> 25) &
          occupied;
      if ((grown & targets) == targets) return Verdict::kJoined;
      if (grown == reached) break;
      reached = grown;
    }
    if ((reached & (kMasks.shell | ground)) == 0) {
      for (Bits b = reached; b != 0; b &= b - 1) {
        const auto low = static_cast<uint64_t>(b);
        const int k =
            low != 0 ? __builtin_ctzll(low) : 64 + __builtin_ctzll(static_cast<uint64_t>(b >> 64));
        cut->push_back(i + offset_[static_cast<std::size_t>(k)]);
      }
      return Verdict::kCut;
    }
    allGrounded &= (reached & ground) != 0;
    pending &= ~reached;
  }
  return allGrounded ? Verdict::kJoined : Verdict::kUnknown;
}

PlaneLocalTest::PlaneLocalTest(const GridLayout& layout) : stride_(layout.faceStrides()) {
  const Cell lo = layout.cell(0), hi = layout.cell(layout.size() - 1);
  extent_ = {hi.x - lo.x + 1, hi.y - lo.y + 1, hi.z - lo.z + 1};
  for (unsigned mask = 0; mask < 64; ++mask) {
    RingRule& rule = rings_[mask];
    std::array<int32_t, 6> offset{};
    int m = 0;
    for (unsigned bits = mask; bits != 0; bits &= bits - 1) {
      offset[static_cast<std::size_t>(m++)] =
          stride_[static_cast<std::size_t>(__builtin_ctz(bits))];
    }
    if (!sample_cell::isInsertable(static_cast<uint8_t>(mask))) {  // at most one face an axis
      rule.need = 1;  // never a candidate: nothing joins
      continue;
    }
    rule.pairs = m == 3 ? 3 : m == 2 ? 1 : 0;
    rule.need = std::max(m - 1, 0);
    const std::array<std::array<int, 2>, 3> pairs = {{{0, 1}, {0, 2}, {1, 2}}};
    for (std::size_t k = 0; k < static_cast<std::size_t>(rule.pairs); ++k) {
      const int32_t a = offset[static_cast<std::size_t>(pairs[k][0])];
      const int32_t b = offset[static_cast<std::size_t>(pairs[k][1])];
      rule.pair[k] = {a + b, 2 * a, 2 * a + b, 2 * a + 2 * b, a + 2 * b, 2 * b};
    }
  }
}

bool PlaneLocalTest::planesJoin(const uint8_t* cells, int32_t i) const {
  const unsigned mask = cells[i] & sample_cell::kMask;
  std::array<int, 6> dir{};
  int m = 0;
  for (unsigned bits = mask; bits != 0; bits &= bits - 1) {
    dir[static_cast<std::size_t>(m++)] = __builtin_ctz(bits);
  }
  if (!sample_cell::isInsertable(static_cast<uint8_t>(mask))) return false;
  auto pair = [&](std::size_t a, std::size_t b) { return pairJoins(cells, i, dir[a], dir[b]); };
  if (m < 2) return true;
  if (m == 2) return pair(0, 1);
  // Two of the three pairs. The ground, if a neighbour, is the last (kFaceOffsets order), and
  // its pairs join at once by their diagonals.
  const bool first = pair(0, 1);
  return pair(0, 2) ? first || pair(1, 2) : first && pair(1, 2);
}

bool PlaneLocalTest::pairJoins(const uint8_t* cells, int32_t i, int da, int db) const {
  // The flood is the same either way round, so x, if it is one of the pair's axes, is made u:
  // then a row of the window is eight cells side by side in memory, one load.
  if (db / 2 == 0) std::swap(da, db);
  const int32_t sa = stride_[static_cast<std::size_t>(da)];
  const int32_t sb = stride_[static_cast<std::size_t>(db)];
  if ((cells[i + sa + sb] & sample_cell::kOccupied) != 0)
    return true;  // the diagonal (a ground cell too)
  // The window, clipped to the grid: u runs along a, v along b. u = -1 and v = -1 are always
  // in it, as every neighbour of a cube is (GridLayout); the far side may not be.
  const std::array<int32_t, 3> at = {i % extent_[0], i / extent_[0] % extent_[1],
                                     i / (extent_[0] * extent_[1])};
  auto reach = [&](int d) {  // cells of the grid beyond i in direction d, at most 6
    const auto axis = static_cast<std::size_t>(d / 2);
    const bool forward = d % 2 == 0;  // kFaceOffsets: +x, -x, +y, -y, +z, -z
    return std::min(6, forward ? extent_[axis] - 1 - at[axis] : at[axis]);
  };
  const int uhi = reach(da), vhi = reach(db);
  auto bit = [](int u, int v) { return uint64_t{1} << ((u + 1) + 8 * (v + 1)); };
  const int32_t size = extent_[0] * extent_[1] * extent_[2];
  const uint64_t columns = (uint64_t{2} << (uhi + 1)) - 1;  // bits of u in [-1, uhi]
  uint64_t occupied = 0;
  for (int v = -1; v <= vhi; ++v) {
    const int32_t row = i + v * sb;
    // Along +x, u = -1..6 lie at row - 1..row + 6; along -x, at row + 1 down to row - 6, so
    // the bytes come reversed.
    const int32_t first = da == 0 ? row - 1 : row - 6;
    uint64_t bits = 0;
    if (da / 2 == 0 && first >= 0 && first + 8 <= size) {
      uint64_t w = 0;
      std::memcpy(&w, cells + first, 8);
      if (da == 1) w = __builtin_bswap64(w);
      // The occupied bit (bit 7) of each byte, gathered by one multiplication.
      bits = (((w & 0x8080808080808080ULL) * 0x0002040810204081ULL) >> 56) & columns;
    } else {
      for (int u = -1; u <= uhi; ++u) {
        bits |= static_cast<uint64_t>(cells[row + u * sa] >> 7) << (u + 1);
      }
    }
    occupied |= bits << (8 * (v + 1));
  }
  occupied &= ~bit(0, 0);  // paths avoid the cube itself
  // Flood from c + a until c + b is reached or the flood stops growing. A shift along u that
  // crosses a row's end is masked off; one along v past the window falls off the word.
  constexpr uint64_t kFirstColumn = 0x0101010101010101ULL;
  constexpr uint64_t kLastColumn = kFirstColumn << 7;
  const uint64_t target = bit(0, 1);
  uint64_t reached = bit(1, 0);
  for (;;) {
    const uint64_t grown = (reached | (reached << 1 & ~kFirstColumn) |
                            (reached >> 1 & ~kLastColumn) | reached << 8 | reached >> 8) &
                           occupied;
    if ((grown & target) != 0) return true;
    if (grown == reached) return false;
    reached = grown;
  }
}

}  // namespace swarmbuild
