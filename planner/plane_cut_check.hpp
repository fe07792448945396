#pragma once

#include "planner/lattice_grid.hpp"
#include "planner/sample_cell.hpp"

#include <array>
#include <cstdint>

namespace swarmbuild {

/// Sufficient tests that removing a cube disconnects nothing, in the planes of its pairs of
/// face neighbours: for neighbours c + a and c + b, a path of occupied cells from one to the
/// other that stays in their plane through c and avoids c. Enough pairs joined to span every
/// neighbour (one of two, two of three) prove the removal safe: every part that hung on the
/// cube then hangs on another of its neighbours, and one of them reaches the ground without
/// the cube. They settle what the diagonals leave on tunnelled shapes: the ring goes around a
/// 1-wide tunnel, the plane around a tunnel up to five wide. Neither ever says a removal is
/// unsafe: false means "unknown". Read the sampler's packed cells (bit 7 occupied, bits 0-5
/// the face mask) of an insertable cube i, whose occupied neighbours lie on distinct axes.
class PlaneCutCheck {
 public:
  PlaneCutCheck() = default;
  explicit PlaneCutCheck(const GridLayout& layout);

  /// Each pair by its diagonal cell c + a + b or, failing that, by the ring of five cells
  /// around the diagonal on its far side (c + 2a, c + 2a + b, c + 2a + 2b, c + a + 2b, c + 2b).
  /// At most 18 loads.
  bool ringsJoin(const uint8_t* cells, int32_t i) const {
    return rings_[cells[i] & sample_cell::kMask].joins(cells, i);
  }

  /// Each pair by its diagonal or a path inside the 8x8 window of its plane, c + u a + v b for
  /// u, v in [-1, 6] (clipped to the grid), one 64-bit word flooded with shifts.
  bool planesJoin(const uint8_t* cells, int32_t i) const;

 private:
  // ringsJoin's table line for a face mask: per pair, the diagonal and the ring; `need`
  // joined pairs span the neighbours. A pair with the ground always has its diagonal (a
  // ground cell), so its ring, which would lie below the grid, is never read.
  struct RingRule {
    std::array<std::array<int32_t, 6>, 3> pair{};  // [k][0] the diagonal, [k][1-5] the ring
    int32_t pairs = 0;
    int32_t need = 0;
    bool joins(const uint8_t* cells, int32_t i) const {
      int32_t joined = 0;
      for (std::size_t k = 0; k < static_cast<std::size_t>(pairs); ++k) {
        const std::array<int32_t, 6>& p = pair[k];
        auto cell = [&](std::size_t r) { return static_cast<unsigned>(cells[i + p[r]]); };
        // The ring's five cells with `&`, not `&&`: one branch fewer to mispredict.
        joined += (cell(0) & sample_cell::kOccupied) != 0 ||
                  (cell(1) & cell(2) & cell(3) & cell(4) & cell(5) & sample_cell::kOccupied) != 0;
      }
      return joined >= need;
    }
  };

  bool pairJoins(const uint8_t* cells, int32_t i, int da, int db) const;

  std::array<RingRule, 64> rings_{};
  std::array<int32_t, 6> stride_{};  // face neighbour offsets, kFaceOffsets order
  std::array<int32_t, 3> extent_{};  // grid cells along x, y, z
};

}  // namespace swarmbuild
