#include "planner/plane_cut_check.hpp"

#include <algorithm>
#include <cstring>

namespace swarmbuild {

PlaneCutCheck::PlaneCutCheck(const GridLayout& layout) : stride_(layout.faceStrides()) {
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

bool PlaneCutCheck::planesJoin(const uint8_t* cells, int32_t i) const {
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

bool PlaneCutCheck::pairJoins(const uint8_t* cells, int32_t i, int da, int db) const {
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
