#pragma once

#include "maps/cell.hpp"
#include "planner/assembly_state.hpp"
#include "planner/attachment_rates.hpp"
#include "planner/lattice_grid.hpp"
#include "planner/random.hpp"
#include "planner/rules.hpp"

#include <cstdint>
#include <vector>

namespace swarmbuild {

/// Outcome of planning, as a value (OMPL's PlannerStatus).
enum class PlanStatus {
  kOk,        ///< Sequences found.
  kComplete,  ///< Nothing left to assemble.
  kStuck,     ///< No removable cube at some step: no sequence found (a failed sample).
};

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
/// apart, with the assembled cubes fixed. Built once per stage; read-only afterwards, so one
/// snapshot may be shared by generators on several threads.
class StageSnapshot {
 public:
  explicit StageSnapshot(const AssemblyState& state);

  const GridLayout& layout() const { return layout_; }
  const std::vector<CellState>& states() const { return states_; }
  /// 1 for empty cells a module from outside can reach with every remaining cube present.
  const std::vector<uint8_t>& reachable() const { return reachable_; }
  /// Remaining cubes that are accessible now: insertable and next to a reachable cell.
  const std::vector<int32_t>& accessible() const { return accessible_; }
  int32_t remaining() const { return remaining_; }

 private:
  GridLayout layout_;
  std::vector<CellState> states_;
  std::vector<uint8_t> reachable_;
  std::vector<int32_t> accessible_;
  int32_t remaining_ = 0;
};

/// Algorithm 1, the assembly sequence generator. Each step removes a cube drawn uniformly among
/// the currently removable remaining cubes (accessible and not disconnecting), the distribution
/// of the paper's rejection loop: it draws among the accessible cubes and redraws, without
/// replacement, when the draw would disconnect the structure. Accessible cubes are kept
/// incrementally (only the neighbours of a removed cube and of newly reachable cells change).
/// A run with no removable cube reports kStuck; it never spins. Owns scratch state sized to the
/// grid: one generator per thread; the snapshot must outlive it.
class SequenceGenerator {
 public:
  explicit SequenceGenerator(const StageSnapshot& snapshot);

  /// One sample. Costs use `rates`; `recordOrder` keeps the whole assembly order.
  SequenceSample sample(Rng& rng, const AttachmentRates& rates, bool recordOrder = false);

  /// Removal steps taken by all samples so far (for benchmarks).
  uint64_t removals() const { return removals_; }

 private:
  bool accessible(int32_t i) const;
  void offer(int32_t i);  // adds i to the candidates if it is accessible now
  void dropCandidate(int32_t i);
  void afterRemoval(int32_t i);  // updates reachability and candidates around i
  void restore();                // back to the snapshot

  const StageSnapshot* snapshot_;
  const GridLayout* layout_;
  std::vector<CellState> states_;
  std::vector<uint8_t> reachable_;
  std::vector<int32_t> candidates_;
  std::vector<int32_t> candidatePos_;  // index in candidates_, or -1
  std::vector<int32_t> removed_;       // undo log: cubes removed this sample
  std::vector<int32_t> opened_;        // undo log: cells made reachable this sample
  std::vector<int32_t> flood_;
  ConnectivityChecker connectivity_;
  uint64_t removals_ = 0;
};

}  // namespace swarmbuild
