#pragma once

// The sampler behind SequenceGenerator (planner/sequence_generator.hpp): its tables, lanes and
// hot loops. Private to the planner and its tests; docs/performance.md says why each step is
// exact.

#include "maps/cell.hpp"
#include "planner/attachment_rates.hpp"
#include "planner/lattice_grid.hpp"
#include "planner/plane_cut_check.hpp"
#include "planner/random.hpp"
#include "planner/rules.hpp"
#include "planner/sample_cell.hpp"
#include "planner/sequence_generator.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace swarmbuild {

/// What SequenceGenerator does, and how: a random disassembly that draws among the accessible
/// cubes and redraws when the draw would disconnect the structure. Accessible cubes are kept
/// incrementally (only the neighbours of a removed cube and of newly reachable cells change). A
/// cube found to cut off a part A is not removable while a cube of A is left (removals never add
/// connections), and A is gone once the cubes of A next to it are: so it keeps their faces, and
/// its draws are refused by its own cell's byte until they are empty. Owns its scratch state,
/// sized to the grid, and a copy of the layout: one sampler per thread.
///
/// The hot loop (stepFast()) keeps its state in registers and settles almost every draw by a
/// table line and three loads, for two samples in turn; the planes and the search go to
/// stepSlowly().
class DisassemblySampler {
 public:
  /// Ready for reset(); allocates for `layout`.
  explicit DisassemblySampler(const GridLayout& layout);
  DisassemblySampler(const DisassemblySampler&) = delete;
  DisassemblySampler& operator=(const DisassemblySampler&) = delete;

  /// SequenceGenerator's operations, with the same contracts.
  void reset(const StageSnapshot& snapshot);
  SequenceSample sample(Rng& rng, const AttachmentRates& rates, bool recordOrder);
  void sampleBatch(std::span<Rng> rngs, const AttachmentRates& rates,
                   std::span<SequenceSample> out);
  uint64_t removals() const { return removals_; }
  uint64_t searchedCells() const { return connectivity_.searchedCells(); }
  /// Whether the hot loop tries the rings itself on this grid (see ringsInLoop_; for tests).
  bool ringsInLoop() const { return ringsInLoop_; }
  /// Whether the slow path still tries the planes on this grid (see planesOn_; for tests).
  bool planesOn() const { return planesOn_; }

 private:
  // An accessible remaining cube, and what is known of it, in one word so that an append is
  // one store: the cell in the low half; in the high half 0, or for a cube refused because its
  // removal would cut off a part A, A's contacts: the faces of the cube that touch A, a face
  // mask. It stays refused while one of them is occupied (docs/performance.md says why).
  struct AccessibleCube {
    uint64_t bits;
    static AccessibleCube of(int32_t cell) { return {static_cast<uint32_t>(cell)}; }
    int32_t cell() const { return static_cast<int32_t>(static_cast<uint32_t>(bits)); }
    unsigned contacts() const { return static_cast<unsigned>(bits >> 32); }
  };
  // Draws of refused cubes that the hot loop makes again in one step, with replacement,
  // before it leaves the step to stepSlowly(), which draws without.
  static constexpr int kRedraws = 16;
  // What the sampler needs of a candidate by its face mask, one table line: the fast
  // sufficient test that its removal disconnects nothing (the cell diagonals that join its
  // neighbours pairwise, and how many must be occupied) and the expected attachment time of
  // its configuration (NaN for a configuration no removable cube has).
  struct alignas(32) MaskRule {
    std::array<int32_t, 3> offset{};
    int32_t need = 0;  // occupied diagonals needed, times kOccupied (the occupied bit's value)
    double expected = 0;

    // True if the diagonals prove that removing cube c, whose face mask this line is for,
    // disconnects nothing.
    bool joins(const uint8_t* cells, std::ptrdiff_t c) const {
      return (cells[c + offset[0]] & sample_cell::kOccupied) +
                 (cells[c + offset[1]] & sample_cell::kOccupied) +
                 (cells[c + offset[2]] & sample_cell::kOccupied) >=
             need;
    }
  };
  // The hot loop's tables, together so that one register addresses both.
  struct Tables {
    std::array<MaskRule, 64> rules;
    sample_cell::NeighbourTable neighbour = sample_cell::kNeighbourTable;
  };
  // The sample in progress: its copy of the cells and its undo logs.
  struct Lane {
    std::vector<uint8_t> cells;              // sample_cell bytes, kept up to date
    std::vector<AccessibleCube> candidates;  // capacity: remaining + 8, for branch-free appends
    std::vector<int32_t> removed;            // removal order; undo log (capacity: remaining)
    std::vector<int32_t> opened;             // undo log: sealed cells opened
    SmallRng rng;                            // the sample's draws, seeded from its Rng at start()
    int32_t size = 0;                        // candidates
    int32_t steps = 0;
    double cost = 0;
    std::size_t pending = 0;             // a draw runFast() left to stepSlowly()
    const int32_t* redrawsAt = nullptr;  // the step (its place in `removed`) of the redraws
    int redraws = 0;                     // draws of refused cubes in that step
    bool stuck = false;
    bool current = false;  // cells and buffers are ready for this snapshot
  };

  // Why the hot loop stopped (kContinue: it did not).
  enum class Exit { kContinue, kDone, kStuck, kSlowDraw, kCavity };
  struct Hot;

  void setLayout(const GridLayout& layout);
  void setRates(const AttachmentRates& rates);  // the rules' expected times
  void start(Lane& lane, Rng& rng);             // copies the snapshot into the lane on first use
  // A whole sample: removes cubes until none is left or none is removable (lane.stuck).
  void run(Lane& lane, int32_t total);
  // Two whole samples, stepped together.
  void runPair(Lane& a, Lane& b, int32_t total);
  // The hot loops: removals whose first draw the diagonals settle, with no calls, for one
  // sample or two in turn. They look for cavities that open only if kSealed (the snapshot has
  // sealed cells), and try the rings where a diagonal is missing only if kRings (ringsInLoop_).
  template <bool kSealed, bool kRings>
  Exit stepFast(Hot& h, Lane& lane, std::ptrdiff_t sy, std::ptrdiff_t sz) const;
  template <bool kSealed, bool kRings>
  Exit runFast(Lane& lane, int32_t total);
  template <bool kSealed, bool kRings>
  void runFastPair(Lane& a, Lane& b, int32_t total, Exit& exitA, Exit& exitB);
  // runFast and runFastPair with the snapshot's kSealed and the grid's kRings.
  Exit runFastOnce(Lane& lane, int32_t total);
  void runFastPairOnce(Lane& a, Lane& b, int32_t total, Exit& exitA, Exit& exitB);
  // Does what the hot loop stopped for; false once the sample is over.
  bool resume(Lane& lane, Exit exit);
  // Finishes the step runFast() stopped at; false if no candidate is removable.
  bool stepSlowly(Lane& lane);
  // Whether candidate j is removable: a cube refused before, or one that needs the planes or
  // a search. Records a refusal.
  bool testSlowly(Lane& lane, std::size_t j);
  // The quick tests: the diagonals, then the rings around missing ones (the hot loop tries
  // both on a tunnelled grid, the diagonals alone elsewhere).
  bool quicklyJoined(const uint8_t* cells, int32_t c) const {
    return tables_.rules[cells[c] & sample_cell::kMask].joins(cells, c) ||
           plane_.ringsJoin(cells, c);
  }
  // The planes, where they pay (see planesOn_).
  bool planesJoin(const uint8_t* cells, int32_t c);
  // The face of c whose cube neighbour hangs on c alone (its only occupied face), or -1: then
  // c cuts it off. Most cuts on the sponge are such a cube.
  int hangingFace(const uint8_t* cells, int32_t c) const;
  void openAround(Lane& lane, int32_t removedCell);     // the cavities a removal opened
  void openSealed(Lane& lane, int32_t first);           // floods a cavity a removal opened
  SequenceSample finish(Lane& lane, bool recordOrder);  // the result; back to the snapshot

  const StageSnapshot* snapshot_ = nullptr;
  GridLayout layout_;
  Tables tables_;
  PlaneCutCheck plane_;
  std::array<Lane, 2> lanes_;  // two samples stepped together, each in a grid of its own
  std::vector<int32_t> flood_;
  ConnectivityChecker connectivity_;
  uint64_t removals_ = 0;
  // The rings in the hot loop pay on tunnelled shapes (a tenth of the sponge's draws, which
  // would otherwise leave the loop) and cost a solid shape 4 %, whose loop then has fewer
  // registers. So the loop starts without them on each grid, the slow step counts the draws
  // they settle, and once those are a fiftieth of the removals the loop takes them in. The
  // samples are the same either way: the same draws get the same answers.
  bool ringsInLoop_ = false;
  uint64_t ringDraws_ = 0;     // first draws the rings settled in the slow step, on this grid
  uint64_t gridRemovals_ = 0;  // removals on this grid
  // The planes join a third of what reaches them on the sponge, and nothing on the hand, where
  // they cost 2 % of an assembly: they are dropped on a grid where they join less than a
  // sixteenth of their first kPlanesTrial tries. The samples are the same either way: the
  // search gives the same answers.
  static constexpr uint64_t kPlanesTrial = 1024;
  bool planesOn_ = true;
  uint64_t planesTried_ = 0;
  uint64_t planesJoined_ = 0;
};

}  // namespace swarmbuild
