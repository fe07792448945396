#pragma once

#include "maps/cell.hpp"
#include "planner/assembly_state.hpp"
#include "planner/attachment_rates.hpp"
#include "planner/lattice_grid.hpp"
#include "planner/random.hpp"
#include "planner/rules.hpp"
#include "planner/wide_local_test.hpp"

#include <array>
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

 private:
  const GridLayout* layout_;
  const std::vector<CellState>* states_;
  std::vector<uint8_t> cells_;
  std::vector<int32_t> accessible_;
  int32_t remaining_ = 0;
};

/// Algorithm 1, the assembly sequence generator. Each step removes a cube drawn uniformly among
/// the currently removable remaining cubes (accessible and not disconnecting), the distribution
/// of the paper's rejection loop: it draws among the accessible cubes and redraws, without
/// replacement, when the draw would disconnect the structure. Accessible cubes are kept
/// incrementally (only the neighbours of a removed cube and of newly reachable cells change).
/// A cube found to cut off a part A is not removable while a cube of A is left (removals never
/// add connections): it is passed over without a search for as many steps as A has cubes left,
/// then A is counted again, and only once A is gone is it searched again. A run with no removable
/// cube reports kStuck; it never spins. Owns its scratch state, sized to the grid, and a copy
/// of the layout: one generator per thread, reusable across stages with reset().
///
/// sampleBatch() steps up to kLanes independent samples in turn, one removal each, each in a
/// grid of its own, so that one core overlaps their latencies. Every sample's result depends
/// only on its own generator of random numbers: a batch gives what sample() gives one by one.
class SequenceGenerator {
 public:
  /// Samples a batch steps together.
  static constexpr int kLanes = 4;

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

  /// rngs.size() <= kLanes samples at once: out[l] is drawn with rngs[l] and is what
  /// sample(rngs[l], rates) would give. out.size() must equal rngs.size().
  void sampleBatch(std::span<Rng> rngs, const AttachmentRates& rates,
                   std::span<SequenceSample> out);

  /// Removal steps taken by all samples so far (for benchmarks).
  uint64_t removals() const { return removals_; }
  /// Cells expanded by global connectivity searches so far (for benchmarks).
  uint64_t searchedCells() const { return connectivity_.searchedCells(); }

 private:
  // An accessible remaining cube, and the step before which it is known not removable (it cuts
  // off a part that is not gone yet).
  struct Candidate {
    // One word, so that an append is one store: the cell in the low half, the step in the
    // high half (0 for a cube never rejected).
    uint64_t bits;
    static Candidate of(int32_t cell) { return {static_cast<uint32_t>(cell)}; }
    int32_t cell() const { return static_cast<int32_t>(static_cast<uint32_t>(bits)); }
    int32_t retestAt() const { return static_cast<int32_t>(bits >> 32); }
    void setRetestAt(int32_t step) {
      bits = static_cast<uint32_t>(bits) | static_cast<uint64_t>(static_cast<uint32_t>(step)) << 32;
    }
  };
  // The fast sufficient test that a removal disconnects nothing, by table: for each face mask,
  // the cell diagonals that join its neighbours pairwise and how many must be occupied.
  struct Diagonals {
    std::array<int32_t, 3> offset{};
    int need = 0;
  };
  // The part a rejected candidate would cut off: cubes [begin, begin + size) of the lane's
  // cut pool, those of them still there.
  struct CutPart {
    int32_t begin = 0;
    int32_t size = 0;
  };
  // One sample in progress: its own copy of the cells and its undo logs.
  struct Lane {
    std::vector<uint8_t> cells;         // sample_cell bytes, kept up to date
    std::vector<Candidate> candidates;  // capacity: remaining + 8, for branch-free appends
    std::vector<int32_t> removed;       // removal order; undo log (capacity: remaining)
    std::vector<int32_t> opened;        // undo log: sealed cells opened
    std::vector<CutPart> cutOf;         // by cell, for candidates rejected in this sample
    std::vector<int32_t> cutPool;
    Rng* rng = nullptr;
    int32_t size = 0;  // candidates
    int32_t steps = 0;
    double cost = 0;
    int lastK = 0;
    bool stuck = false;
    bool current = false;  // cells and buffers are ready for this snapshot
  };

  void setLayout(const GridLayout& layout);
  void start(Lane& lane, Rng& rng);  // copies the snapshot into the lane on first use
  // One removal; false if no candidate is removable (stuck).
  bool advance(Lane& lane, int32_t step, const std::array<double, 4>& expected);
  void openSealed(Lane& lane, int32_t first);             // floods a cavity a removal opened
  int32_t cubesLeftInCut(Lane& lane, int32_t candidate);  // of the part it would cut off
  SequenceSample finish(Lane& lane, bool recordOrder);    // the result; back to the snapshot

  const StageSnapshot* snapshot_ = nullptr;
  GridLayout layout_;
  std::array<Diagonals, 64> diagonals_{};
  WideLocalTest wide_;
  std::array<Lane, kLanes> lanes_;
  std::vector<int32_t> flood_;
  ConnectivityChecker connectivity_;
  uint64_t removals_ = 0;
};

}  // namespace swarmbuild
