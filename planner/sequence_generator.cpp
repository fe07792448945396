#include "planner/sequence_generator.hpp"

#include "maps/error.hpp"

#include <utility>

namespace swarmbuild {

StageSnapshot::StageSnapshot(const AssemblyState& state)
    : layout_(state.layout()), states_(state.states()) {
  computeReachable(layout_, states_.data(), reachable_);
  for (const Cell& c : state.target().cells()) {
    const int32_t i = layout_.index(c);
    if (states_[i] != CellState::kRemaining) continue;
    ++remaining_;
    if (!isInsertable(layout_, states_.data(), i)) continue;
    for (int32_t d : layout_.faceStrides()) {
      if (reachable_[i + d]) {
        accessible_.push_back(i);
        break;
      }
    }
  }
}

SequenceGenerator::SequenceGenerator(const StageSnapshot& snapshot)
    : snapshot_(&snapshot),
      layout_(&snapshot.layout()),
      states_(snapshot.states()),
      reachable_(snapshot.reachable()),
      candidatePos_(snapshot.layout().size(), -1),
      connectivity_(snapshot.layout()) {}

bool SequenceGenerator::accessible(int32_t i) const {
  if (states_[i] != CellState::kRemaining || !isInsertable(*layout_, states_.data(), i)) {
    return false;
  }
  for (int32_t d : layout_->faceStrides()) {
    if (reachable_[i + d]) return true;
  }
  return false;
}

void SequenceGenerator::offer(int32_t i) {
  if (candidatePos_[i] >= 0 || !accessible(i)) return;
  candidatePos_[i] = static_cast<int32_t>(candidates_.size());
  candidates_.push_back(i);
}

void SequenceGenerator::dropCandidate(int32_t i) {
  const int32_t pos = candidatePos_[i];
  const int32_t last = candidates_.back();
  candidates_[pos] = last;
  candidatePos_[last] = pos;
  candidates_.pop_back();
  candidatePos_[i] = -1;
}

void SequenceGenerator::afterRemoval(int32_t i) {
  // Removing a cube only frees space: insertability of its neighbours and reachability can
  // only grow, so candidates are only ever added here.
  // A candidate always touches a reachable cell, so its cell joins the reachable space and
  // may open a cavity behind it.
  bool touchesReachable = false;
  for (int32_t d : layout_->faceStrides()) touchesReachable |= reachable_[i + d] != 0;
  SWARMBUILD_DEMAND(touchesReachable, "a removed cube touches the reachable space");
  flood_.clear();
  flood_.push_back(i);
  reachable_[i] = 1;
  opened_.push_back(i);
  for (std::size_t h = 0; h < flood_.size(); ++h) {
    for (int32_t d : layout_->faceStrides()) {
      const int32_t n = flood_[h] + d;
      if (states_[n] == CellState::kRemaining) {
        offer(n);
      } else if (states_[n] == CellState::kEmpty && !reachable_[n]) {
        reachable_[n] = 1;
        opened_.push_back(n);
        flood_.push_back(n);
      }
    }
  }
}

void SequenceGenerator::restore() {
  for (int32_t i : removed_) states_[i] = CellState::kRemaining;
  for (int32_t i : opened_) reachable_[i] = 0;
  for (int32_t i : candidates_) candidatePos_[i] = -1;
  removed_.clear();
  opened_.clear();
  candidates_.clear();
}

SequenceSample SequenceGenerator::sample(Rng& rng, const AttachmentRates& rates, bool recordOrder) {
  SequenceSample out;
  for (int32_t i : snapshot_->accessible()) {
    candidatePos_[i] = static_cast<int32_t>(candidates_.size());
    candidates_.push_back(i);
  }
  int32_t remaining = snapshot_->remaining();
  if (remaining == 0) {
    out.status = PlanStatus::kComplete;
    return out;
  }
  int32_t last = -1;
  int lastK = 0;
  while (remaining > 0) {
    // Draw uniformly among the candidates not yet rejected in this step; rejected ones are
    // swapped to the tail, so the draw is uniform over the removable ones.
    std::size_t untested = candidates_.size();
    int32_t chosen = -1;
    while (untested > 0) {
      const std::size_t j = rng.uniformBelow(untested);
      const int32_t c = candidates_[j];
      if (connectivity_.removalKeepsConnected(states_.data(), c)) {
        chosen = c;
        break;
      }
      --untested;
      std::swap(candidates_[j], candidates_[untested]);
      candidatePos_[candidates_[j]] = static_cast<int32_t>(j);
      candidatePos_[candidates_[untested]] = static_cast<int32_t>(untested);
    }
    if (chosen < 0) {
      out.status = PlanStatus::kStuck;
      break;
    }
    // The configuration the cube has when it is assembled: its occupied neighbours now.
    const int k = occupiedFaces(*layout_, states_.data(), chosen);
    SWARMBUILD_DEMAND(k >= 1 && k <= 3, "a removable cube has 1 to 3 occupied neighbours");
    out.cost += rates.expectedTime(k);
    dropCandidate(chosen);
    states_[chosen] = CellState::kEmpty;
    removed_.push_back(chosen);
    afterRemoval(chosen);
    last = chosen;
    lastK = k;
    --remaining;
    ++out.steps;
    ++removals_;
  }
  if (remaining == 0) {
    out.status = PlanStatus::kOk;
    out.first = layout_->cell(last);
    out.firstConfiguration = lastK;
  }
  if (recordOrder) {
    out.order.reserve(removed_.size());
    for (auto it = removed_.rbegin(); it != removed_.rend(); ++it) {
      out.order.push_back(layout_->cell(*it));
    }
  }
  restore();
  return out;
}

}  // namespace swarmbuild
