#include "planner/sequence_generator.hpp"

#include "maps/error.hpp"
#include "planner/sample_cell.hpp"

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
    : layout_(&state.layout()), states_(&state.states()), cells_(state.targetCells()) {
  remaining_ = static_cast<int32_t>(state.remainingCount());
  for (const Cell& c : state.assembled()) {
    cells_[static_cast<std::size_t>(layout_->index(c))] &=
        static_cast<uint8_t>(~sample_cell::kFlag);
  }
  for (int32_t i : state.targetAccessible()) {
    if ((*states_)[i] == CellState::kRemaining) accessible_.push_back(i);
  }
}

namespace {

SequenceSample completeSample() {
  SequenceSample out;
  out.status = PlanStatus::kComplete;
  return out;
}

}  // namespace

SequenceGenerator::SequenceGenerator(const GridLayout& layout) : connectivity_(layout_) {
  setLayout(layout);
}

SequenceGenerator::SequenceGenerator(const StageSnapshot& snapshot)
    : SequenceGenerator(snapshot.layout()) {
  reset(snapshot);
}

void SequenceGenerator::setLayout(const GridLayout& layout) {
  // The checker keeps pointing at layout_, which is reassigned in place; only its buffers
  // need resizing.
  layout_ = layout;
  for (Lane& lane : lanes_) {
    lane.cells.assign(layout_.size(), 0);
    lane.cutOf.clear();  // allocated at the first rejection: most shapes have none
  }
  connectivity_ = ConnectivityChecker(layout_);
  wide_ = WideLocalTest(layout_);
  const std::array<int32_t, 6>& face = layout_.faceStrides();
  for (unsigned mask = 0; mask < 64; ++mask) {
    Diagonals& t = diagonals_[mask];
    std::array<int32_t, 3> offset = {0, 0, 0};
    int m = 0;
    for (unsigned bits = mask; bits != 0 && m < 3; bits &= bits - 1) {
      offset[static_cast<std::size_t>(m++)] = face[static_cast<std::size_t>(__builtin_ctz(bits))];
    }
    if (!isInsertableMask(static_cast<uint8_t>(mask))) {
      t.need = 4;  // never: only insertable cubes are candidates
    } else if (m == 2) {
      t.offset.fill(offset[0] + offset[1]);  // the one diagonal, counted three times
      t.need = 3;
    } else if (m == 3) {
      t.offset = {offset[0] + offset[1], offset[0] + offset[2], offset[1] + offset[2]};
      t.need = 2;  // two joined pairs span all three neighbours
    }              // zero or one neighbour: nothing to split, need 0
  }
}

void SequenceGenerator::reset(const StageSnapshot& snapshot) {
  const Eigen::AlignedBox3i& box = snapshot.layout().box();
  if (box.min() != layout_.box().min() || box.max() != layout_.box().max()) {
    setLayout(snapshot.layout());  // a new target: a new grid
  }
  for (Lane& lane : lanes_) lane.current = false;  // copied from the snapshot when first used
  snapshot_ = &snapshot;
}

void SequenceGenerator::start(Lane& lane, Rng& rng) {
  if (!lane.current) {
    std::copy(snapshot_->cells().begin(), snapshot_->cells().end(), lane.cells.begin());
    const auto remaining = static_cast<std::size_t>(snapshot_->remaining());
    if (lane.candidates.size() < remaining + 8) lane.candidates.resize(remaining + 8);
    if (lane.removed.size() < remaining) lane.removed.resize(remaining);
    lane.current = true;  // finish() restores it
  }
  lane.rng = &rng;
  lane.size = 0;
  lane.steps = 0;
  lane.cost = 0;
  lane.lastK = 0;
  lane.stuck = false;
  lane.cutPool.clear();
  for (int32_t i : snapshot_->accessible()) {
    lane.cells[i] &= static_cast<uint8_t>(~sample_cell::kFlag);
    lane.candidates[static_cast<std::size_t>(lane.size++)] = Candidate::of(i);
  }
}

__attribute__((always_inline)) inline bool SequenceGenerator::advance(
    Lane& lane, int32_t step, const std::array<double, 4>& expected) {
  uint8_t* cells = lane.cells.data();
  Candidate* candidates = lane.candidates.data();
  Rng& rng = *lane.rng;
  // Draw uniformly among the candidates not yet rejected in this step; rejected ones are
  // swapped to the tail, so the draw is uniform over the removable ones. A candidate known
  // to cut off a part of c cubes is rejected without a search for the next c steps.
  auto untested = static_cast<uint64_t>(lane.size);
  int32_t chosen = -1;
  std::size_t at = 0;
  while (untested > 0) {
    const std::size_t j = rng.uniformBelow(untested);
    const int32_t c = candidates[j].cell();
    if (candidates[j].retestAt() <= step) {
      // Rejected before, for cutting off a part: still not removable while a cube of it is
      // left, and not for as many steps as there are.
      const int32_t left = candidates[j].retestAt() != 0 ? cubesLeftInCut(lane, c) : 0;
      if (left > 0) [[unlikely]] {
        candidates[j].setRetestAt(step + left);
      } else {
        const Diagonals& t = diagonals_[cells[c] & sample_cell::kMask];
        const int joins = (cells[c + t.offset[0]] >> 7) + (cells[c + t.offset[1]] >> 7) +
                          (cells[c + t.offset[2]] >> 7);
        if (joins >= t.need) {
          chosen = c;
          at = j;
          break;
        }
        // The 5x5x5 box next, then a search.
        int32_t cut = 0;
        const auto begin = static_cast<int32_t>(lane.cutPool.size());
        const WideLocalTest::Verdict local =
            wide_.test(cells, c, cells[c] & sample_cell::kMask, &lane.cutPool);
        if (local == WideLocalTest::Verdict::kJoined) {
          chosen = c;
          at = j;
          break;
        }
        const SampleCells packed{cells, snapshot_->states().data()};
        if (local == WideLocalTest::Verdict::kCut) {
          cut = static_cast<int32_t>(lane.cutPool.size()) - begin;
          for (std::size_t k = static_cast<std::size_t>(begin); k < lane.cutPool.size(); ++k) {
            if (packed.base[lane.cutPool[k]] == CellState::kFixed) {
              cut = std::numeric_limits<int32_t>::max();  // never removable again
              lane.cutPool.resize(static_cast<std::size_t>(begin));
              break;
            }
          }
        } else if (connectivity_.removalKeepsConnected(packed, c, &cut, &lane.cutPool)) {
          chosen = c;
          at = j;
          break;
        }
        if (lane.cutOf.empty()) [[unlikely]]
          lane.cutOf.resize(lane.cells.size());
        lane.cutOf[static_cast<std::size_t>(c)] = {
            begin, static_cast<int32_t>(lane.cutPool.size()) - begin};
        candidates[j].setRetestAt(cut > std::numeric_limits<int32_t>::max() - step
                                      ? std::numeric_limits<int32_t>::max()
                                      : step + cut);
      }
    }
    --untested;
    std::swap(candidates[j], candidates[untested]);
  }
  if (chosen < 0) return false;
  // The configuration the cube has when it is assembled: its occupied neighbours now.
  const auto mask = static_cast<uint8_t>(cells[chosen] & sample_cell::kMask);
  const int k = sample_cell::kFaceCount[mask];
  SWARMBUILD_DEMAND(k >= 1 && k <= 3, "a removable cube has 1 to 3 occupied neighbours");
  lane.cost += expected[static_cast<std::size_t>(k)];
  lane.lastK = k;
  auto size = static_cast<std::size_t>(lane.size - 1);
  candidates[at] = candidates[size];
  cells[chosen] = mask;  // empty and reachable: it was accessible
  lane.removed[static_cast<std::size_t>(step)] = chosen;
  // Removing a cube only frees space: its neighbours lose a face, and the remaining ones that
  // are now insertable next to the reachable cell it leaves become candidates. The append is
  // branch-free (the buffer has room past the last candidate). An empty neighbour still sealed
  // opens a cavity.
  unsigned sealed = 0;
  const std::array<int32_t, 6>& face = layout_.faceStrides();
  for (int d = 0; d < 6; ++d) {
    const int32_t n = chosen + face[static_cast<std::size_t>(d)];
    const unsigned t = sample_cell::kNeighbourTable.entry[d][cells[n]];
    cells[n] = static_cast<uint8_t>(t);
    candidates[size] = Candidate::of(n);
    size += t >> 15;
    sealed |= t;
  }
  lane.size = static_cast<int32_t>(size);
  if ((sealed & sample_cell::kOpensCavity) != 0) [[unlikely]] {
    for (int32_t d : face) {
      if (sample_cell::isSealed(cells[chosen + d])) openSealed(lane, chosen + d);
    }
  }
  return true;
}

int32_t SequenceGenerator::cubesLeftInCut(Lane& lane, int32_t candidate) {
  // Keeps the cubes still there, so that the next count reads only those.
  CutPart& part = lane.cutOf[static_cast<std::size_t>(candidate)];
  int32_t* cubes = lane.cutPool.data() + part.begin;
  int32_t left = 0;
  for (int32_t k = 0; k < part.size; ++k) {
    cubes[left] = cubes[k];
    left += lane.cells[static_cast<std::size_t>(cubes[k])] >> 7;
  }
  part.size = left;
  return left;
}

void SequenceGenerator::openSealed(Lane& lane, int32_t first) {
  // A cavity behind a removed cube: its cells become reachable, and the remaining cubes around
  // them become candidates once insertable. Rare; most removals open none.
  uint8_t* cells = lane.cells.data();
  const std::array<int32_t, 6>& face = layout_.faceStrides();
  flood_.clear();
  cells[first] &= static_cast<uint8_t>(~sample_cell::kFlag);
  lane.opened.push_back(first);
  flood_.push_back(first);
  for (std::size_t h = 0; h < flood_.size(); ++h) {
    for (int32_t d : face) {
      const int32_t n = flood_[h] + d;
      const uint8_t b = cells[n];
      if (sample_cell::isDormant(b) && sample_cell::isInsertable(b)) {
        cells[n] = static_cast<uint8_t>(b & ~sample_cell::kFlag);
        lane.candidates[static_cast<std::size_t>(lane.size++)] = Candidate::of(n);
      } else if (sample_cell::isSealed(b)) {
        cells[n] = static_cast<uint8_t>(b & ~sample_cell::kFlag);
        lane.opened.push_back(n);
        flood_.push_back(n);
      }
    }
  }
}

SequenceSample SequenceGenerator::finish(Lane& lane, bool recordOrder) {
  SequenceSample out;
  const int32_t steps = lane.steps;
  out.steps = steps;
  out.cost = lane.cost;
  removals_ += static_cast<uint64_t>(steps);
  const std::vector<uint8_t>& snap = snapshot_->cells();
  if (!lane.stuck) {
    out.status = PlanStatus::kOk;
    out.first = layout_.cell(lane.removed[static_cast<std::size_t>(steps - 1)]);
    out.firstConfiguration = lane.lastK;
  } else {
    out.status = PlanStatus::kStuck;
    // The candidates left by a stuck sample go back too.
    for (int32_t c = 0; c < lane.size; ++c) {
      const int32_t i = lane.candidates[static_cast<std::size_t>(c)].cell();
      lane.cells[i] = snap[i];
    }
  }
  if (recordOrder) {
    out.order.reserve(static_cast<std::size_t>(steps));
    for (int32_t r = steps - 1; r >= 0; --r) {
      out.order.push_back(layout_.cell(lane.removed[static_cast<std::size_t>(r)]));
    }
  }
  // Undo what the sample changed, or copy the snapshot back when that is cheaper (a whole
  // disassembly of a compact shape touches a good part of the grid). Every cell the sample
  // wrote is a removed cube, a face neighbour of one, an opened cell or a candidate left over
  // by a stuck sample; each goes back to its snapshot byte.
  if (static_cast<std::size_t>(steps) * 8 >= lane.cells.size()) {
    std::copy(snap.begin(), snap.end(), lane.cells.begin());
  } else {
    const std::array<int32_t, 6>& face = layout_.faceStrides();
    for (int32_t r = 0; r < steps; ++r) {
      const int32_t i = lane.removed[static_cast<std::size_t>(r)];
      lane.cells[i] = snap[i];
      for (int32_t d : face) lane.cells[i + d] = snap[i + d];
    }
    for (int32_t i : lane.opened) lane.cells[i] = snap[i];
  }
  lane.opened.clear();
  return out;
}

void SequenceGenerator::sampleBatch(std::span<Rng> rngs, const AttachmentRates& rates,
                                    std::span<SequenceSample> out) {
  SWARMBUILD_DEMAND(rngs.size() == out.size() && rngs.size() <= static_cast<std::size_t>(kLanes),
                    "sampleBatch: one result per generator, at most kLanes");
  const int32_t total = snapshot_->remaining();
  if (total == 0) {
    for (SequenceSample& s : out) s = completeSample();
    return;
  }
  const std::array<double, 4> expected = {0, rates.expectedTime(1), rates.expectedTime(2),
                                          rates.expectedTime(3)};
  const std::size_t lanes = rngs.size();
  for (std::size_t l = 0; l < lanes; ++l) start(lanes_[l], rngs[l]);
  std::size_t live = lanes;
  for (int32_t step = 0; step < total && live > 0; ++step) {
    for (std::size_t l = 0; l < lanes; ++l) {
      Lane& lane = lanes_[l];
      if (lane.stuck) continue;
      if (advance(lane, step, expected)) {
        lane.steps = step + 1;
      } else {
        lane.stuck = true;
        --live;
      }
    }
  }
  for (std::size_t l = 0; l < lanes; ++l) out[l] = finish(lanes_[l], false);
}

SequenceSample SequenceGenerator::sample(Rng& rng, const AttachmentRates& rates, bool recordOrder) {
  const int32_t total = snapshot_->remaining();
  if (total == 0) return completeSample();
  const std::array<double, 4> expected = {0, rates.expectedTime(1), rates.expectedTime(2),
                                          rates.expectedTime(3)};
  Lane& lane = lanes_[0];
  start(lane, rng);
  for (int32_t step = 0; step < total; ++step) {
    if (!advance(lane, step, expected)) {
      lane.stuck = true;
      break;
    }
    lane.steps = step + 1;
  }
  return finish(lane, recordOrder);
}

}  // namespace swarmbuild
