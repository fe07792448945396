#pragma once

#include "maps/cell.hpp"
#include "planner/assembly_state.hpp"
#include "planner/lattice_grid.hpp"

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace swarmbuild {

/// How the planner protects site sets against parallel deposits (DESIGN.md section 3).
enum class SiteSafety {
  kNone,   ///< The paper: each site is safe on its own (sequential arrivals only).
  kJoint,  ///< Sites and every outstanding site together: any subset, any order, stays live.
};

std::string_view toString(SiteSafety safety);
/// Parses "none" or "joint"; throws Error naming the value otherwise.
SiteSafety parseSiteSafety(std::string_view text);

/// A set W of cells that may be filled, in any subset and any order, on top of an assembled
/// state B: the published and not yet confirmed sites. The certificate of joint safety is the
/// lemma of docs/site-safety.md: if
///   (1) every w in W is an empty target cell,
///   (2) w is insertable even when every other cell of W is filled,
///   (3) w is reachable from outside even when every other cell of W is filled,
///   (4) W has a support order (each w touches the ground, B, or an earlier w), and
///   (5) B + W can be completed (a completion found by Algorithm 1 proves it),
/// then every state B + X, X a subset of W, can be completed: fill W - X in the support order
/// (each stays legal by 1-4, since X only adds support and (2, 3) hold in the worst case),
/// then follow the completion of (5). A line gap (two cells of B + W with only unfilled target
/// cells between them on a lattice line) violates (5) and is rejected early, since it is the
/// common way two sites conflict.
///
/// The set is built one cell at a time; tryAdd checks (1)-(4) and the line gaps for the new
/// cell against the cells already in. Not thread safe; holds a copy of the grid (O(cells)).
class JointSiteSet {
 public:
  /// Starts from `state` (B) with `outstanding` (cells already out there, in a support
  /// order) in the set unconditionally: they may be filled whatever the planner decides now.
  /// Violations among them (which the planner's own protocol never produces) are listed by
  /// outstandingViolations(). Throws Error if an outstanding cell is not an empty target cell.
  JointSiteSet(const AssemblyState& state, const std::vector<Cell>& outstanding);

  /// Adds `cell` if (1)-(4) and the line-gap test still hold for the whole set with it;
  /// otherwise leaves the set unchanged and returns why (a short phrase).
  std::optional<std::string> tryAdd(Cell cell);
  /// Takes back the cell added last by tryAdd (not an outstanding one).
  void removeLast();

  /// The cells added by tryAdd, in order.
  const std::vector<Cell>& added() const { return added_; }
  /// Outstanding then added cells: a support order of the whole set.
  std::vector<Cell> all() const;
  /// Outstanding cells that break (2)-(4) or make a line gap, with the reason.
  const std::vector<std::pair<Cell, std::string>>& outstandingViolations() const {
    return outstandingViolations_;
  }
  /// B with every cell of the set filled: the worst case, whose completion is condition (5).
  AssemblyState worstCase() const;

 private:
  std::optional<std::string> check(int32_t i) const;  // (1)-(4) and gaps for i, not yet in
  bool reachableWorstCase() const;                    // (3) for the whole set

  const AssemblyState* state_;
  GridLayout layout_;
  std::vector<CellState> worst_;  // kFixed for built and for set cells; kEmpty else
  std::vector<uint8_t> target_;   // 1 for target cells
  std::vector<int32_t> outstanding_;
  std::vector<Cell> added_;
  std::vector<int32_t> addedIndex_;
  std::vector<std::pair<Cell, std::string>> outstandingViolations_;
  mutable std::vector<uint8_t> reachable_;
};

/// Whether filling any subset of `sites`, in any order, on top of `state` always leaves a
/// state that can be completed: conditions (1)-(5) of JointSiteSet, with up to `attempts`
/// runs of Algorithm 1 for (5). Sound, not complete: false may also mean "not proven".
struct SafetyCertificate {
  bool safe = false;
  std::string reason;            ///< Why not, naming the cell (empty when safe).
  std::vector<Cell> completion;  ///< When safe: a completion of state + sites.
};
SafetyCertificate certifyJointlySafe(const AssemblyState& state, const std::vector<Cell>& sites,
                                     uint64_t seed, int attempts = 4);

}  // namespace swarmbuild
