#pragma once

#include "planner/lattice_grid.hpp"

#include <cstdint>

namespace swarmbuild {

/// One byte per grid cell: what the sampler needs to know of the cell during a disassembly,
/// packed so that a removal reads and writes one byte per neighbour.
///
///   bits 0-5  face mask: bit d set when face neighbour d (kFaceOffsets order) is occupied
///   bit 6     kFlag: on an occupied cell, a remaining cube not yet a candidate ("dormant");
///             on an empty cell, not reachable from outside
///   bit 7     kOccupied: a cube (fixed or remaining) or the ground
///
/// A fixed cube or the ground has kFlag clear: it never becomes a candidate.
namespace sample_cell {

constexpr uint8_t kMask = 0x3F;
constexpr uint8_t kFlag = 0x40;
constexpr uint8_t kOccupied = 0x80;

/// Occupied and dormant: a remaining cube that has not yet been a candidate.
constexpr bool isDormant(uint8_t b) { return (b & (kOccupied | kFlag)) == (kOccupied | kFlag); }
/// Empty and not (yet) reachable from outside.
constexpr bool isSealed(uint8_t b) { return (b & (kOccupied | kFlag)) == kFlag; }
/// Insertable: no axis with both ends occupied. Takes a packed cell or a bare face mask
/// (occupiedFaceMask in planner/rules.hpp): the flag bits fall outside the 0x15 pattern.
constexpr bool isInsertable(uint8_t b) { return (b & (b >> 1) & 0x15) == 0; }

/// What a removal does to the cell next to it, by table, so that the six updates of a removal
/// take a load each: entry [d][b] is for a cell b whose neighbour on the side opposite to d
/// (kFaceOffsets order) was removed, i.e. the neighbour of the removed cube in direction d.
///   bits 0-7  the cell's new byte: face bit d ^ 1 cleared, and kFlag cleared when it becomes a
///             candidate (a dormant cube, now insertable; it touches the freed cell, which is
///             reachable)
///   bit 8     it is an empty cell still sealed: a cavity to open
///   bit 16    it becomes a candidate (the only bit above 15, so that entry >> 16 counts it)
constexpr uint32_t kOpensCavity = 1u << 8;
constexpr uint32_t kBecomesCandidate = 1u << 16;

struct NeighbourTable {
  uint32_t entry[6][256];
};

constexpr NeighbourTable makeNeighbourTable() {
  NeighbourTable t{};
  for (int d = 0; d < 6; ++d) {
    for (int v = 0; v < 256; ++v) {
      auto b = static_cast<uint8_t>(v & ~(1 << (d ^ 1)));
      uint32_t out = b;
      if (isDormant(b) && isInsertable(b)) out = (b & ~kFlag) | kBecomesCandidate;
      if (isSealed(b)) out |= kOpensCavity;
      t.entry[d][v] = out;
    }
  }
  return t;
}

inline constexpr NeighbourTable kNeighbourTable = makeNeighbourTable();

/// Occupied faces of a face mask (a table: no popcount instruction is assumed).
inline constexpr uint8_t kFaceCount[64] = {
    0, 1, 1, 2, 1, 2, 2, 3, 1, 2, 2, 3, 2, 3, 3, 4, 1, 2, 2, 3, 2, 3, 3, 4, 2, 3, 3, 4, 3, 4, 4, 5,
    1, 2, 2, 3, 2, 3, 3, 4, 2, 3, 3, 4, 3, 4, 4, 5, 2, 3, 3, 4, 3, 4, 4, 5, 3, 4, 4, 5, 4, 5, 5, 6};

}  // namespace sample_cell

/// The sampler's packed cells over the stage's states (which say what an occupied cell is).
struct SampleCells {
  const uint8_t* cells;
  const CellState* base;
};
}  // namespace swarmbuild
