#pragma once

#include "maps/cell.hpp"
#include "planner/assembly_state.hpp"
#include "planner/attachment_rates.hpp"
#include "planner/lattice_grid.hpp"
#include "planner/random.hpp"
#include "planner/rules.hpp"

#include <cstdint>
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
/// apart, with the assembled cubes fixed. Cheap to build (it refers to the state's grid and
/// to its cached reachable space); the state must outlive it and stay unchanged meanwhile.
/// Read-only, so one snapshot may be shared by generators on several threads.
class StageSnapshot {
 public:
  explicit StageSnapshot(const AssemblyState& state);

  const GridLayout& layout() const { return *layout_; }
  const std::vector<CellState>& states() const { return *states_; }
  /// 1 for empty cells a module from outside can reach with every remaining cube present.
  const std::vector<uint8_t>& reachable() const { return *reachable_; }
  /// occupiedFaceMask of every cell (AssemblyState::targetFaceMasks).
  const std::vector<uint8_t>& faceMasks() const { return *faceMasks_; }
  /// Remaining cubes that are accessible now: insertable and next to a reachable cell.
  const std::vector<int32_t>& accessible() const { return accessible_; }
  int32_t remaining() const { return remaining_; }

 private:
  const GridLayout* layout_;
  const std::vector<CellState>* states_;
  const std::vector<uint8_t>* reachable_;
  const std::vector<uint8_t>* faceMasks_;
  std::vector<int32_t> accessible_;
  int32_t remaining_ = 0;
};

/// Algorithm 1, the assembly sequence generator. Each step removes a cube drawn uniformly among
/// the currently removable remaining cubes (accessible and not disconnecting), the distribution
/// of the paper's rejection loop: it draws among the accessible cubes and redraws, without
/// replacement, when the draw would disconnect the structure. Accessible cubes are kept
/// incrementally (only the neighbours of a removed cube and of newly reachable cells change).
/// A cube found to cut off a part of c cubes is known not removable for the next c steps and
/// is passed over without a search (removals never add connections). A run with no removable
/// cube reports kStuck; it never spins. Owns its scratch state, sized to the grid, and a copy
/// of the layout: one generator per thread, reusable across stages with reset().
class SequenceGenerator {
 public:
  /// Ready for reset(); allocates for `layout`.
  explicit SequenceGenerator(const GridLayout& layout);
  /// Ready to sample from `snapshot` (which must outlive the samples).
  explicit SequenceGenerator(const StageSnapshot& snapshot);
  SequenceGenerator(const SequenceGenerator&) = delete;
  SequenceGenerator& operator=(const SequenceGenerator&) = delete;

  /// Starts sampling from `snapshot`: O(grid cells) copy, no allocation unless the layout
  /// changed.
  void reset(const StageSnapshot& snapshot);

  /// One sample. Costs use `rates`; `recordOrder` keeps the whole assembly order.
  SequenceSample sample(Rng& rng, const AttachmentRates& rates, bool recordOrder = false);

  /// Removal steps taken by all samples so far (for benchmarks).
  uint64_t removals() const { return removals_; }
  /// Cells expanded by global connectivity searches so far (for benchmarks).
  uint64_t searchedCells() const { return connectivity_.searchedCells(); }

 private:
  void dropCandidate(int32_t i);
  void afterRemoval(int32_t i);  // updates reachability and candidates around i
  void restore();                // back to the snapshot

  const StageSnapshot* snapshot_ = nullptr;
  GridLayout layout_;
  std::vector<CellState> states_;
  std::vector<uint8_t> reachable_;
  std::vector<uint8_t> faceMasks_;  // occupiedFaceMask of every cell, kept up to date
  std::vector<int32_t> candidates_;
  std::vector<int32_t> candidatePos_;  // index in candidates_, or -1
  std::vector<int32_t> retestAt_;      // step before which a cube is known not removable
  std::vector<int32_t> delayed_;       // undo log: cubes with retestAt_ set
  std::vector<int32_t> removed_;       // undo log: cubes removed this sample
  std::vector<int32_t> opened_;        // undo log: cells made reachable this sample
  std::vector<int32_t> flood_;
  ConnectivityChecker connectivity_;
  uint64_t removals_ = 0;
};

}  // namespace swarmbuild
