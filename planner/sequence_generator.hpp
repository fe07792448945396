#pragma once

#include "maps/cell.hpp"
#include "planner/assembly_state.hpp"
#include "planner/attachment_rates.hpp"
#include "planner/lattice_grid.hpp"
#include "planner/plane_cut_check.hpp"
#include "planner/random.hpp"
#include "planner/rules.hpp"
#include "planner/sample_cell.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

namespace swarmbuild {

/// Outcome of planning, as a value (OMPL's PlannerStatus).
enum class PlanStatus {
  kOk,        ///< Sequences found.
  kComplete,  ///< Nothing left to assemble.
  kStuck,     ///< No removable cube at some step: no sequence found (a failed sample).
};

/// "ok", "complete" or "stuck", for texts and JSON.
std::string_view toString(PlanStatus status);

/// One run of Algorithm 1: a random disassembly of what remains, read backwards.
struct SequenceSample {
  PlanStatus status = PlanStatus::kStuck;
  Cell first;                  ///< The cube removed last = assembled first (valid if kOk).
  int firstConfiguration = 0;  ///< Its configuration k at assembly.
  double cost = 0;             ///< Sum of E[k] over the sequence, seconds (valid if kOk).
  int32_t steps = 0;           ///< Removals made (== cubes remaining if kOk).
  std::vector<Cell> order;     ///< Assembly order, if recorded (first() is order.front()).
};

/// Where every sample of one stage starts: the assembly state seen as a structure to take
/// apart, with the assembled cubes fixed. Built once per stage in O(grid cells) (a copy of the
/// state's stage-invariant cells with the fixed cubes' flags cleared); it refers to the state's
/// grid, so the state must outlive it and stay unchanged meanwhile. Read-only, so one snapshot
/// may be shared by generators on several threads.
class StageSnapshot {
 public:
  explicit StageSnapshot(const AssemblyState& state);

  const GridLayout& layout() const { return *layout_; }
  const std::vector<CellState>& states() const { return *states_; }
  /// Every cell as the sampler starts with it (planner/sample_cell.hpp): remaining cubes
  /// dormant, fixed cubes and the ground not, empty cells flagged unless reachable from outside
  /// with every remaining cube present.
  const std::vector<uint8_t>& cells() const { return cells_; }
  /// Remaining cubes that are accessible now: insertable and next to a reachable cell.
  const std::vector<int32_t>& accessible() const { return accessible_; }
  int32_t remaining() const { return remaining_; }
  /// True if some empty cell is sealed (a cavity, not reachable from outside): only then can a
  /// removal open one.
  bool sealed() const { return sealed_; }

 private:
  const GridLayout* layout_;
  const std::vector<CellState>* states_;
  std::vector<uint8_t> cells_;
  std::vector<int32_t> accessible_;
  int32_t remaining_ = 0;
  bool sealed_ = false;
};

/// Algorithm 1, the assembly sequence generator. Each step removes a cube drawn uniformly among
/// the currently removable remaining cubes (accessible and not disconnecting), the distribution
/// of the paper's rejection loop: it draws among the accessible cubes and redraws when the draw
/// would disconnect the structure. Accessible cubes are kept incrementally (only the neighbours
/// of a removed cube and of newly reachable cells change). A cube found to cut off a part A is
/// not removable while a cube of A is left (removals never add connections), and A is gone once
/// the cubes of A next to it are: so it keeps their faces, and its draws are refused by its own
/// cell's byte until they are empty. A run with no removable cube reports kStuck; it never
/// spins. Owns its scratch state, sized to the grid, and a copy of the layout: one generator
/// per thread, reusable across stages with reset().
///
/// The hot loop (stepFast()) keeps its state in registers and settles almost every draw by a
/// table line and three loads, for two samples in turn; the planes and the search go to
/// stepSlowly(). docs/performance.md says why each step is exact.
class SequenceGenerator {
 public:
  /// Samples a planner hands a worker at once (sampleBatch), to spread the pool's overhead.
  static constexpr int kBatch = 2;

  /// Ready for reset(); allocates for `layout`.
  explicit SequenceGenerator(const GridLayout& layout);
  /// Ready to sample from `snapshot` (which must outlive the samples).
  explicit SequenceGenerator(const StageSnapshot& snapshot);
  SequenceGenerator(const SequenceGenerator&) = delete;
  SequenceGenerator& operator=(const SequenceGenerator&) = delete;

  /// Starts sampling from `snapshot`. Each lane copies it (O(grid cells)) when first used; no
  /// allocation unless the layout changed or the stage has more cubes left than any before.
  void reset(const StageSnapshot& snapshot);

  /// One sample. Costs use `rates`; `recordOrder` keeps the whole assembly order.
  SequenceSample sample(Rng& rng, const AttachmentRates& rates, bool recordOrder = false);

  /// Several samples, two at a time stepped together: out[l] is drawn with rngs[l] and is what
  /// sample(rngs[l], rates) would give. out.size() must equal rngs.size().
  void sampleBatch(std::span<Rng> rngs, const AttachmentRates& rates,
                   std::span<SequenceSample> out);

  /// Removal steps taken by all samples so far (for benchmarks).
  uint64_t removals() const { return removals_; }
  /// Cells expanded by global connectivity searches so far (for benchmarks).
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
  struct Candidate {
    uint64_t bits;
    static Candidate of(int32_t cell) { return {static_cast<uint32_t>(cell)}; }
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
    std::vector<uint8_t> cells;         // sample_cell bytes, kept up to date
    std::vector<Candidate> candidates;  // capacity: remaining + 8, for branch-free appends
    std::vector<int32_t> removed;       // removal order; undo log (capacity: remaining)
    std::vector<int32_t> opened;        // undo log: sealed cells opened
    SmallRng rng;                       // the sample's draws, seeded from its Rng at start()
    int32_t size = 0;                   // candidates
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
