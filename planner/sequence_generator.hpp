#pragma once

#include "maps/cell.hpp"
#include "planner/assembly_state.hpp"
#include "planner/attachment_rates.hpp"
#include "planner/lattice_grid.hpp"
#include "planner/random.hpp"

#include <cstdint>
#include <memory>
#include <span>
#include <string_view>
#include <vector>

namespace swarmbuild {

class DisassemblySampler;  // planner/sequence_generator_internal.hpp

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
/// would disconnect the structure. A run with no removable cube reports kStuck; it never spins.
/// Owns its scratch state, sized to the grid: one generator per thread, reusable across stages
/// with reset(). How it is fast and why that keeps the distribution exact:
/// planner/sequence_generator_internal.hpp and docs/performance.md.
class SequenceGenerator {
 public:
  /// Samples a planner hands a worker at once (sampleBatch), to spread the pool's overhead.
  static constexpr int kBatch = 2;

  /// Ready for reset(); allocates for `layout`.
  explicit SequenceGenerator(const GridLayout& layout);
  /// Ready to sample from `snapshot` (which must outlive the samples).
  explicit SequenceGenerator(const StageSnapshot& snapshot);
  ~SequenceGenerator();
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
  uint64_t removals() const;
  /// Cells expanded by global connectivity searches so far (for benchmarks).
  uint64_t searchedCells() const;
  /// Whether the hot loop tries the rings itself on this grid (for tests).
  bool ringsInLoop() const;
  /// Whether the slow path still tries the planes on this grid (for tests).
  bool planesOn() const;

 private:
  std::unique_ptr<DisassemblySampler> sampler_;  // never null
};

}  // namespace swarmbuild
