#include "world/transport_model.hpp"

#include "planner/random.hpp"
#include "planner/rules.hpp"
#include "planner/sampling_planner.hpp"

#include <fmt/format.h>

#include <utility>

namespace swarmbuild {

std::string deathWitness(const AssemblyState& state, Cell around) {
  const GridLayout& layout = state.layout();
  const std::vector<CellState>& s = state.states();
  if (!layout.inBox(around)) return {};
  const int32_t i = layout.index(around);
  for (int d = 0; d < 6; ++d) {
    const int32_t step = layout.faceStride(d);
    int32_t j = i + step;
    int gap = 0;
    while (s[static_cast<std::size_t>(j)] == CellState::kRemaining) {
      j += step;
      ++gap;
    }
    if (gap > 0 && isOccupied(s[static_cast<std::size_t>(j)]) && isOccupied(s[i])) {
      return fmt::format("{} unfilled target cell{} between {} and {}", gap, gap == 1 ? "" : "s",
                         toString(around), toString(layout.cell(j)));
    }
  }
  return {};
}

ConstructionWorld::ConstructionWorld(const AssemblyState& state, uint64_t seed,
                                     TransportRun& record,
                                     std::function<void(std::size_t)> onProgress)
    : physical_(state), seed_(seed), record_(&record), onProgress_(std::move(onProgress)) {}

bool ConstructionWorld::deposit(Cell cell, int robot, int64_t siteEpoch) {
  if (physical_.checkPlacement(cell) != PlacementVerdict::kLegal) {
    ++record_->invalidPlacements;
    return false;
  }
  physical_.place(cell);
  const int step = static_cast<int>(record_->placements.size()) + 1;
  record_->placements.push_back({step, queue_.now(), cell, robot, siteEpoch});
  if (record_->deadStates == 0) {
    std::string witness = deathWitness(physical_, cell);
    if (!witness.empty()) {
      record_->deadStates = 1;
      record_->deadAt = step;
      record_->deadWitness = std::move(witness);
    }
  }
  if (onProgress_) onProgress_(physical_.assembled().size());
  return true;
}

void ConstructionWorld::run(TransportModel& model) {
  model.start();
  while (true) {
    if (const std::optional<StopReason> reason = model.stopReason()) {
      record_->stopReason = *reason;
      break;
    }
    if (!queue_.step()) {
      record_->stopReason = StopReason::kNoEventLeft;
      break;
    }
  }
  record_->complete = physical_.complete();
  record_->totalTime = queue_.now();
  if (!record_->complete) {
    record_->finalLive =
        findCompletion(physical_, deriveSeed(seed_, "final"), kFinalLivenessAttempts).has_value();
    if (!record_->finalLive && record_->deadStates == 0) {
      record_->deadStates = 1;
      record_->deadWitness =
          fmt::format("no completion of the final state found ({} runs of Algorithm 1)",
                      kFinalLivenessAttempts);
    }
  }
  model.finish();
}

}  // namespace swarmbuild
