#pragma once
// The exact liveness oracle: can a partly built target still be completed by legal placements
// (DESIGN.md section 1, the hollow rule included)? A depth-first search over every placement
// order with memoisation over the subsets of the remaining cells: small states only
// (remaining <= 64, and in practice a few dozen). Used to check joint site safety by brute
// force.

#include "maps/shape_map.hpp"
#include "tests/support/reference_rules.hpp"

#include <cstdint>
#include <stdexcept>
#include <unordered_map>
#include <vector>

namespace swarmbuild::reference {

class LivenessOracle {
 public:
  explicit LivenessOracle(const ShapeMap& target) : target_(target) {}

  /// True if some order of legal placements completes the target from `built`.
  bool isLive(const CellSet& built) {
    remaining_.clear();
    for (const Cell& c : target_.cells()) {
      if (!built.count(c)) remaining_.push_back(c);
    }
    if (remaining_.size() > 64) throw std::invalid_argument("LivenessOracle: too many cells");
    base_ = built;
    memo_.clear();
    return live(0);
  }

  /// States the last isLive call visited (its cost).
  std::size_t visited() const { return memo_.size(); }

 private:
  bool live(uint64_t filled) {
    const std::size_t n = remaining_.size();
    if (n == 0 || filled == (n == 64 ? ~uint64_t{0} : (uint64_t{1} << n) - 1)) return true;
    auto it = memo_.find(filled);
    if (it != memo_.end()) return it->second;
    CellSet present = base_;
    for (std::size_t i = 0; i < n; ++i) {
      if (filled >> i & 1u) present.insert(remaining_[i]);
    }
    bool result = false;
    for (std::size_t i = 0; i < n && !result; ++i) {
      if (filled >> i & 1u) continue;
      if (legalPlacement(present, target_, remaining_[i])) {
        result = live(filled | uint64_t{1} << i);
      }
    }
    memo_.emplace(filled, result);
    return result;
  }

  const ShapeMap& target_;
  std::vector<Cell> remaining_;
  CellSet base_;
  std::unordered_map<uint64_t, bool> memo_;
};

}  // namespace swarmbuild::reference
