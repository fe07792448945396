#include "planner/site_safety.hpp"

#include "maps/error.hpp"
#include "planner/rules.hpp"
#include "planner/sample_cell.hpp"
#include "planner/sampling_planner.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace swarmbuild {

std::string_view toString(SiteSafety safety) {
  switch (safety) {
    case SiteSafety::kNone:
      return "none";
    case SiteSafety::kJoint:
      return "joint";
  }
  return "?";
}

SiteSafety parseSiteSafety(std::string_view text) {
  if (text == "none") return SiteSafety::kNone;
  if (text == "joint") return SiteSafety::kJoint;
  throw Error(fmt::format("--site-safety {}: expected none or joint", text));
}

namespace {

std::string cellText(Cell c) { return fmt::format("({}, {}, {})", c.x, c.y, c.z); }

}  // namespace

JointSiteSet::JointSiteSet(const AssemblyState& state, const std::vector<Cell>& outstanding)
    : state_(&state), layout_(state.layout()) {
  const std::vector<CellState>& s = state.states();
  worst_.resize(s.size());
  target_.assign(s.size(), 0);
  for (std::size_t i = 0; i < s.size(); ++i) {
    worst_[i] = s[i] == CellState::kRemaining ? CellState::kEmpty : s[i];
    target_[i] = isCube(s[i]) ? 1 : 0;
  }
  for (Cell c : outstanding) {
    if (!layout_.inBox(c) ||
        s[static_cast<std::size_t>(layout_.index(c))] != CellState::kRemaining) {
      throw Error(
          fmt::format("outstanding site {} is not an empty cell of the target", cellText(c)));
    }
    const int32_t i = layout_.index(c);
    if (worst_[i] != CellState::kEmpty) {
      throw Error(fmt::format("outstanding site {} is listed twice", cellText(c)));
    }
    if (std::optional<std::string> why = check(i)) outstandingViolations_.emplace_back(c, *why);
    worst_[i] = CellState::kFixed;
    outstanding_.push_back(i);
  }
  if (!outstanding_.empty() && !reachableWorstCase()) {
    outstandingViolations_.emplace_back(layout_.cell(outstanding_.back()),
                                        "an outstanding site is shut in by the others");
  }
}

std::optional<std::string> JointSiteSet::check(int32_t i) const {
  if (!target_[i]) return "not in the target";
  if (worst_[i] != CellState::kEmpty) return "already built or already a site";
  const uint8_t mask = occupiedFaceMask(layout_, worst_.data(), i);
  if (mask == 0) return "touches neither the ground, a cube nor another site";
  if (!sample_cell::isInsertable(mask)) return "not insertable once the other sites are filled";
  const std::array<int32_t, 6>& face = layout_.faceStrides();
  for (int d = 0; d < 6; ++d) {
    const int32_t n = i + face[static_cast<std::size_t>(d)];
    // A neighbouring site must stay insertable with this one filled (worst case).
    if (worst_[n] == CellState::kFixed && target_[n] &&
        state_->states()[static_cast<std::size_t>(n)] == CellState::kRemaining) {
      const uint8_t nm =
          static_cast<uint8_t>(occupiedFaceMask(layout_, worst_.data(), n) | (1u << (d ^ 1)));
      if (!sample_cell::isInsertable(nm)) {
        return fmt::format("would wedge the site at {}", cellText(layout_.cell(n)));
      }
    }
    // A line gap: unfilled target cells, then something filled, along direction d.
    int32_t j = n;
    int gap = 0;
    while (target_[j] && worst_[j] == CellState::kEmpty) {
      j += face[static_cast<std::size_t>(d)];
      ++gap;
    }
    if (gap > 0 && isOccupied(worst_[j])) {
      return fmt::format("leaves a gap of {} cell{} before {} that could never be filled", gap,
                         gap == 1 ? "" : "s", cellText(layout_.cell(j)));
    }
  }
  return std::nullopt;
}

bool JointSiteSet::reachableWorstCase() const {
  // A simple path from a site to the outside leaves the site once, so the site is reachable
  // with itself empty exactly when a face neighbour is reachable with it filled.
  computeReachable(layout_, worst_.data(), reachable_, state_->world());
  auto reachable = [&](int32_t i) {
    for (int32_t d : layout_.faceStrides()) {
      if (reachable_[i + d]) return true;
    }
    return false;
  };
  return std::all_of(outstanding_.begin(), outstanding_.end(), reachable) &&
         std::all_of(addedIndex_.begin(), addedIndex_.end(), reachable);
}

std::optional<std::string> JointSiteSet::tryAdd(Cell cell) {
  if (!layout_.inBox(cell)) return "not in the target";
  const int32_t i = layout_.index(cell);
  if (std::optional<std::string> why = check(i)) return why;
  worst_[i] = CellState::kFixed;
  addedIndex_.push_back(i);
  added_.push_back(cell);
  if (!reachableWorstCase()) {
    removeLast();
    return std::string("would shut a site in");
  }
  return std::nullopt;
}

void JointSiteSet::removeLast() {
  SWARMBUILD_DEMAND(!addedIndex_.empty(), "removeLast with no cell added");
  worst_[addedIndex_.back()] = CellState::kEmpty;
  addedIndex_.pop_back();
  added_.pop_back();
}

std::vector<Cell> JointSiteSet::all() const {
  std::vector<Cell> out;
  out.reserve(outstanding_.size() + added_.size());
  for (int32_t i : outstanding_) out.push_back(layout_.cell(i));
  out.insert(out.end(), added_.begin(), added_.end());
  return out;
}

AssemblyState JointSiteSet::worstCase() const { return state_->withFilled(all()); }

SafetyCertificate certifyJointlySafe(const AssemblyState& state, const std::vector<Cell>& sites,
                                     uint64_t seed, int attempts) {
  SafetyCertificate out;
  JointSiteSet set(state, {});
  for (Cell c : sites) {
    if (std::optional<std::string> why = set.tryAdd(c)) {
      out.reason = fmt::format("site {}: {}", cellText(c), *why);
      return out;
    }
  }
  std::optional<std::vector<Cell>> completion = findCompletion(set.worstCase(), seed, attempts);
  if (!completion) {
    out.reason = fmt::format("no completion found with all {} sites filled ({} attempts)",
                             sites.size(), attempts);
    return out;
  }
  out.safe = true;
  out.completion = std::move(*completion);
  return out;
}

}  // namespace swarmbuild
