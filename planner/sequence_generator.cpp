#include "planner/sequence_generator.hpp"

#include "maps/error.hpp"

#include <algorithm>
#include <cassert>
#include <limits>
#include <utility>

namespace swarmbuild {

std::string_view toString(PlanStatus status) {
  switch (status) {
    case PlanStatus::kOk:
      return "ok";
    case PlanStatus::kComplete:
      return "complete";
    case PlanStatus::kStuck:
      return "stuck";
  }
  return "unknown";
}

StageSnapshot::StageSnapshot(const AssemblyState& state)
    : layout_(&state.layout()),
      states_(&state.states()),
      reachable_(&state.targetReachable()),
      faceMasks_(&state.targetFaceMasks()) {
  remaining_ = static_cast<int32_t>(state.remainingCount());
  for (int32_t i : state.targetAccessible()) {
    if ((*states_)[i] == CellState::kRemaining) accessible_.push_back(i);
  }
}

SequenceGenerator::SequenceGenerator(const GridLayout& layout)
    : layout_(layout),
      states_(layout.size(), CellState::kEmpty),
      reachable_(layout.size(), 0),
      candidatePos_(layout.size(), -1),
      retestAt_(layout.size(), 0),
      connectivity_(layout_) {}

SequenceGenerator::SequenceGenerator(const StageSnapshot& snapshot)
    : SequenceGenerator(snapshot.layout()) {
  reset(snapshot);
}

void SequenceGenerator::reset(const StageSnapshot& snapshot) {
  const Eigen::AlignedBox3i& box = snapshot.layout().box();
  if (box.min() != layout_.box().min() || box.max() != layout_.box().max()) {
    // A new target: a new grid. The checker keeps pointing at layout_, which is reassigned in
    // place; only its buffers need resizing.
    layout_ = snapshot.layout();
    candidatePos_.assign(layout_.size(), -1);
    retestAt_.assign(layout_.size(), 0);
    connectivity_ = ConnectivityChecker(layout_);
  }
  states_ = snapshot.states();
  reachable_ = snapshot.reachable();
  faceMasks_ = snapshot.faceMasks();
  snapshot_ = &snapshot;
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
  // only grow, so candidates are only ever added here. A removed cube was accessible, so it
  // touched the reachable space: its cell joins it and may open a cavity behind it. Every
  // remaining cube next to a newly reachable cell is reachable, so only its insertability
  // decides whether it is a candidate.
  assert(std::any_of(layout_.faceStrides().begin(), layout_.faceStrides().end(),
                     [&](int32_t d) { return reachable_[i + d] != 0; }));
  reachable_[i] = 1;
  opened_.push_back(i);
  // A remaining neighbour of a reachable cell becomes a candidate once insertable; an empty
  // unreachable one opens a cavity, to be flooded. Usually none opens, and the flood list
  // stays empty.
  const std::array<int32_t, 6>& face = layout_.faceStrides();
  flood_.clear();
  auto visit = [&](int32_t n) {
    const CellState st = states_[n];
    if (st == CellState::kRemaining) {
      if (candidatePos_[n] < 0 && isInsertableMask(faceMasks_[n])) {
        candidatePos_[n] = static_cast<int32_t>(candidates_.size());
        candidates_.push_back(n);
      }
    } else if (st == CellState::kEmpty && !reachable_[n]) {
      reachable_[n] = 1;
      opened_.push_back(n);
      flood_.push_back(n);
    }
  };
  for (int32_t d : face) visit(i + d);
  for (std::size_t h = 0; h < flood_.size(); ++h) {
    for (int32_t d : face) visit(flood_[h] + d);
  }
}

void SequenceGenerator::restore() {
  // Undo what the sample changed, or copy the snapshot back when that is cheaper (a whole
  // disassembly of a compact shape touches a good part of the grid).
  if (removed_.size() * 16 >= states_.size()) {
    std::copy(snapshot_->states().begin(), snapshot_->states().end(), states_.begin());
    std::copy(snapshot_->reachable().begin(), snapshot_->reachable().end(), reachable_.begin());
    std::copy(snapshot_->faceMasks().begin(), snapshot_->faceMasks().end(), faceMasks_.begin());
  } else {
    const std::array<int32_t, 6>& face = layout_.faceStrides();
    for (int32_t i : removed_) {
      states_[i] = CellState::kRemaining;
      for (int d = 0; d < 6; ++d) faceMasks_[i + face[d]] |= static_cast<uint8_t>(1u << (d ^ 1));
    }
    for (int32_t i : opened_) reachable_[i] = 0;
  }
  for (int32_t i : candidates_) candidatePos_[i] = -1;
  for (int32_t i : delayed_) retestAt_[i] = 0;
  delayed_.clear();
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
  int32_t step = 0;
  while (remaining > 0) {
    // Draw uniformly among the candidates not yet rejected in this step; rejected ones are
    // swapped to the tail, so the draw is uniform over the removable ones. A candidate known
    // to cut off a part of c cubes is rejected without a search for the next c steps.
    std::size_t untested = candidates_.size();
    int32_t chosen = -1;
    while (untested > 0) {
      const std::size_t j = rng.uniformBelow(untested);
      const int32_t c = candidates_[j];
      if (retestAt_[c] <= step) {
        int32_t cut = 0;
        if (removalIsTriviallySafe(layout_, states_.data(), c, faceMasks_[c]) ||
            connectivity_.removalKeepsConnected(states_.data(), faceMasks_.data(), c, faceMasks_[c],
                                                &cut)) {
          chosen = c;
          break;
        }
        if (retestAt_[c] == 0) delayed_.push_back(c);
        retestAt_[c] = cut > std::numeric_limits<int32_t>::max() - step
                           ? std::numeric_limits<int32_t>::max()
                           : step + cut;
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
    const int k = faceCount(faceMasks_[chosen]);
    SWARMBUILD_DEMAND(k >= 1 && k <= 3, "a removable cube has 1 to 3 occupied neighbours");
    out.cost += rates.expectedTime(k);
    dropCandidate(chosen);
    states_[chosen] = CellState::kEmpty;
    for (int d = 0; d < 6; ++d) {
      faceMasks_[chosen + layout_.faceStride(d)] &= static_cast<uint8_t>(~(1u << (d ^ 1)));
    }
    removed_.push_back(chosen);
    afterRemoval(chosen);
    last = chosen;
    lastK = k;
    --remaining;
    ++step;
    ++out.steps;
    ++removals_;
  }
  if (remaining == 0) {
    out.status = PlanStatus::kOk;
    out.first = layout_.cell(last);
    out.firstConfiguration = lastK;
  }
  if (recordOrder) {
    out.order.reserve(removed_.size());
    for (auto it = removed_.rbegin(); it != removed_.rend(); ++it) {
      out.order.push_back(layout_.cell(*it));
    }
  }
  restore();
  return out;
}

}  // namespace swarmbuild
