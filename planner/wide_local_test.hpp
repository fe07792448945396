#pragma once

#include "planner/lattice_grid.hpp"

#include <array>
#include <cstdint>
#include <vector>

namespace swarmbuild {

/// A sufficient test that removing a cube disconnects nothing, over the 5x5x5 box around it:
/// its occupied face neighbours are joined to each other by occupied cells of the box (face
/// moves, never through the cube). Then every part that hung on the cube hangs on another of
/// its neighbours, and one of them reaches the ground without the cube (its first step on a
/// path to the ground), so nothing is cut off. The box is one 125-bit word: it is filled with
/// a load and a multiplication per row of five cells, then flooded with shifts. It settles
/// the loops of tunnelled shapes that the diagonals cannot, at a fraction of a search's cost;
/// when it says no, a search must decide. Reads the sampler's packed cells (bit 7 occupied).
/// Box cells outside the grid count as empty.
class WideLocalTest {
 public:
  WideLocalTest() = default;
  explicit WideLocalTest(const GridLayout& layout);

  enum class Verdict {
    kJoined,   ///< The neighbours are joined inside the box: removing i is safe.
    kCut,      ///< A neighbour's part lies inside the box, away from the ground: i is needed.
    kUnknown,  ///< Neither shown inside the box: a search must decide.
  };

  /// Floods the box without cube i (face mask `faceMask`) from each occupied face neighbour
  /// in turn. kJoined when one flood reaches all of them; kCut when one stops short of the
  /// box's shell and of the ground, its cells then appended to `cut` (grid indices, the ground
  /// never among them). `cells` has layout.size() entries.
  Verdict test(const uint8_t* cells, int32_t i, unsigned faceMask, std::vector<int32_t>* cut) const;

 private:
  __extension__ using Bits = unsigned __int128;

  int32_t size_ = 0;
  std::array<int32_t, 25> rowStart_{};  // offset of the row's dx = -2 cell, row (dy, dz)
  std::array<int32_t, 6> sourceBit_{};  // bit of face neighbour d
  std::array<int32_t, 125> offset_{};   // grid offset of each bit's cell
  std::vector<uint16_t> room_;          // per cell: cells of grid left on each side, 0-2
};

}  // namespace swarmbuild
