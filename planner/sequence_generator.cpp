#include "planner/sequence_generator.hpp"

#include "maps/error.hpp"
#include "planner/sample_cell.hpp"
#include "planner/sequence_generator_internal.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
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
      cells_(state.targetCells()),
      sealed_(state.targetSealed()) {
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

SequenceGenerator::SequenceGenerator(const GridLayout& layout)
    : sampler_(std::make_unique<DisassemblySampler>(layout)) {}

SequenceGenerator::SequenceGenerator(const StageSnapshot& snapshot)
    : SequenceGenerator(snapshot.layout()) {
  reset(snapshot);
}

SequenceGenerator::~SequenceGenerator() = default;

void SequenceGenerator::reset(const StageSnapshot& snapshot) { sampler_->reset(snapshot); }

SequenceSample SequenceGenerator::sample(Rng& rng, const AttachmentRates& rates, bool recordOrder) {
  return sampler_->sample(rng, rates, recordOrder);
}

void SequenceGenerator::sampleBatch(std::span<Rng> rngs, const AttachmentRates& rates,
                                    std::span<SequenceSample> out) {
  sampler_->sampleBatch(rngs, rates, out);
}

uint64_t SequenceGenerator::removals() const { return sampler_->removals(); }
uint64_t SequenceGenerator::searchedCells() const { return sampler_->searchedCells(); }
bool SequenceGenerator::ringsInLoop() const { return sampler_->ringsInLoop(); }
bool SequenceGenerator::planesOn() const { return sampler_->planesOn(); }

DisassemblySampler::DisassemblySampler(const GridLayout& layout) : connectivity_(layout_) {
  setLayout(layout);
}

void DisassemblySampler::setLayout(const GridLayout& layout) {
  // The checker keeps pointing at layout_, which is reassigned in place; only its buffers
  // need resizing.
  layout_ = layout;
  for (Lane& lane : lanes_) {
    lane.cells.assign(layout_.size(), 0);
  }
  connectivity_ = ConnectivityChecker(layout_);
  ringsInLoop_ = false;
  ringDraws_ = 0;
  gridRemovals_ = 0;
  planesOn_ = true;
  planesTried_ = 0;
  planesJoined_ = 0;
  plane_ = PlaneCutCheck(layout_);
  const std::array<int32_t, 6>& face = layout_.faceStrides();
  for (unsigned mask = 0; mask < 64; ++mask) {
    MaskRule& t = tables_.rules[mask];
    std::array<int32_t, 3> offset = {0, 0, 0};
    int m = 0;
    for (unsigned bits = mask; bits != 0 && m < 3; bits &= bits - 1) {
      offset[static_cast<std::size_t>(m++)] = face[static_cast<std::size_t>(__builtin_ctz(bits))];
    }
    if (!sample_cell::isInsertable(static_cast<uint8_t>(mask))) {
      t.need = 4 * sample_cell::kOccupied;  // never: only insertable cubes are candidates
    } else if (m == 2) {
      t.offset.fill(offset[0] + offset[1]);  // the one diagonal, counted three times
      t.need = 3 * sample_cell::kOccupied;
    } else if (m == 3) {
      t.offset = {offset[0] + offset[1], offset[0] + offset[2], offset[1] + offset[2]};
      t.need = 2 * sample_cell::kOccupied;  // two joined pairs span all three neighbours
    }                                       // zero or one neighbour: nothing to split, need 0
  }
}

void DisassemblySampler::reset(const StageSnapshot& snapshot) {
  const Eigen::AlignedBox3i& box = snapshot.layout().box();
  if (box.min() != layout_.box().min() || box.max() != layout_.box().max()) {
    setLayout(snapshot.layout());  // a new target: a new grid
  }
  for (Lane& lane : lanes_) lane.current = false;  // copied from the snapshot when first used
  snapshot_ = &snapshot;
}

void DisassemblySampler::start(Lane& lane, Rng& rng) {
  if (!lane.current) {
    std::copy(snapshot_->cells().begin(), snapshot_->cells().end(), lane.cells.begin());
    const auto remaining = static_cast<std::size_t>(snapshot_->remaining());
    if (lane.candidates.size() < remaining + 8) lane.candidates.resize(remaining + 8);
    if (lane.removed.size() < remaining) lane.removed.resize(remaining);
    lane.current = true;  // finish() restores it
  }
  lane.rng = SmallRng(rng);
  lane.redrawsAt = nullptr;
  lane.redraws = 0;
  lane.size = 0;
  lane.steps = 0;
  lane.cost = 0;
  lane.stuck = false;
  for (int32_t i : snapshot_->accessible()) {
    lane.cells[i] &= static_cast<uint8_t>(~sample_cell::kFlag);
    lane.candidates[static_cast<std::size_t>(lane.size++)] = AccessibleCube::of(i);
  }
}

bool DisassemblySampler::testSlowly(Lane& lane, std::size_t j) {
  uint8_t* cells = lane.cells.data();
  AccessibleCube& candidate = lane.candidates[j];
  const int32_t c = candidate.cell();
  if (candidate.contacts() != 0) {
    // Refused before, for cutting off a part: still not removable while it touches the part.
    if ((cells[c] & candidate.contacts()) != 0) return false;
    candidate = AccessibleCube::of(c);  // the part is gone: a candidate like any other
    if (quicklyJoined(cells, c)) return true;
  }
  // Past the quick tests (a fresh candidate comes here only once it failed them): a hanging
  // neighbour, the planes, then a search. A refusal keeps the faces of c that touch the part.
  unsigned contacts = 0;
  if (const int hanging = hangingFace(cells, c); hanging >= 0) {
    contacts = 1u << hanging;
  } else if (planesJoin(cells, c) ||
             connectivity_.removalKeepsConnected(SampleCells{cells, snapshot_->states().data()}, c,
                                                 &contacts)) {
    return true;
  }
  candidate.bits |= static_cast<uint64_t>(contacts) << 32;
  return false;
}

bool DisassemblySampler::planesJoin(const uint8_t* cells, int32_t c) {
  if (!planesOn_) return false;
  const bool joined = plane_.planesJoin(cells, c);
  planesJoined_ += joined ? 1 : 0;
  if (++planesTried_ == kPlanesTrial && planesJoined_ * 16 < planesTried_) planesOn_ = false;
  return joined;
}

int DisassemblySampler::hangingFace(const uint8_t* cells, int32_t c) const {
  // The ground never hangs: its cells' masks hold their ground neighbours, two at least.
  for (unsigned bits = cells[c] & sample_cell::kMask; bits != 0; bits &= bits - 1) {
    const int d = __builtin_ctz(bits);
    const unsigned faces = cells[c + layout_.faceStride(d)] & sample_cell::kMask;  // c's among them
    if ((faces & (faces - 1)) == 0) return d;
  }
  return -1;
}

namespace {

// Removes the cube c, candidate j; true if that opens a cavity (looked for only if kSealed:
// some empty cell is still sealed). Removing a cube only frees space: its neighbours lose a
// face, and the remaining ones that are now insertable next to the reachable cell it leaves
// become candidates. The append is branch-free: the buffer has room past the last candidate,
// and the count grows by the table's bit. Shared by the fast loop and the slow step, so that
// both do exactly the same. Indices are 64-bit so that none needs widening.
template <bool kSealed>
__attribute__((always_inline)) inline bool removeCandidate(const sample_cell::NeighbourTable& table,
                                                           uint8_t* __restrict cells,
                                                           uint64_t* __restrict candidates,
                                                           std::size_t& size, std::size_t j,
                                                           std::ptrdiff_t c, std::ptrdiff_t sy,
                                                           std::ptrdiff_t sz) {
  --size;
  candidates[j] = candidates[size];
  cells[c] &= sample_cell::kMask;  // empty and reachable: it was accessible
  uint32_t seen = 0;
  const auto update = [&](int d, std::ptrdiff_t n) {
    const uint32_t t = table.entry[d][cells[n]];
    cells[n] = static_cast<uint8_t>(t);
    candidates[size] = static_cast<uint64_t>(n);  // a cell index: never negative
    size += t >> 16;
    if constexpr (kSealed) seen |= t;
  };
  // kFaceOffsets order: +x, -x, +y, -y, +z, -z.
  update(0, c + 1);
  update(1, c - 1);
  update(2, c + sy);
  update(3, c - sy);
  update(4, c + sz);
  update(5, c - sz);
  return kSealed && (seen & sample_cell::kOpensCavity) != 0;
}

}  // namespace

// A sample's state in the hot loop, as locals: the cells are bytes, which may alias anything,
// so anything kept in the lane would be read again after every store.
struct DisassemblySampler::Hot {
  uint8_t* __restrict cells;
  uint64_t* __restrict candidates;
  int32_t* __restrict removed;  // the next removal's place
  int32_t* removedEnd;
  SmallRng rng;
  std::size_t size;
  double cost;

  Hot(Lane& lane, int32_t total)
      : cells(lane.cells.data()),
        candidates(&lane.candidates.data()->bits),
        removed(lane.removed.data() + lane.steps),
        removedEnd(lane.removed.data() + total),
        rng(lane.rng),
        size(static_cast<std::size_t>(lane.size)),
        cost(lane.cost) {}

  void store(Lane& lane) const {
    lane.rng = rng;
    lane.size = static_cast<int32_t>(size);
    lane.steps = static_cast<int32_t>(removed - lane.removed.data());
    lane.cost = cost;
  }
};

template <bool kSealed, bool kRings>
__attribute__((always_inline)) inline DisassemblySampler::Exit DisassemblySampler::stepFast(
    Hot& h, Lane& lane, std::ptrdiff_t sy, std::ptrdiff_t sz) const {
  // One removal whose first draw the diagonals (or, with kRings, the rings) settle. It calls
  // nothing, so that the loops around it keep their state in registers.
  if (h.removed == h.removedEnd) return Exit::kDone;
  if (h.size == 0) [[unlikely]]
    return Exit::kStuck;
  const std::size_t j = h.rng.uniformBelow(h.size);
  uint64_t c = h.candidates[j];
  if (c >> 32 != 0) [[unlikely]] {
    // Refused before: not removable while it touches the part it would cut off, whose faces
    // are the high half (see AccessibleCube). Then the step draws again, with replacement, as the
    // paper's loop does: the draw stays uniform over the removable cubes. After kRedraws in one
    // step, stepSlowly() goes on without replacement, so that a stuck sample ends.
    if ((h.cells[static_cast<uint32_t>(c)] & (c >> 32)) != 0) {
      if (lane.redrawsAt != h.removed) {
        lane.redrawsAt = h.removed;
        lane.redraws = 0;
      }
      if (++lane.redraws <= kRedraws) return Exit::kContinue;
      lane.pending = j;
      return Exit::kSlowDraw;
    }
    c = static_cast<uint32_t>(c);  // the part is gone: a candidate like any other
    h.candidates[j] = c;
  }
  const MaskRule& rule = tables_.rules[h.cells[c] & sample_cell::kMask];
  if (!rule.joins(h.cells, static_cast<std::ptrdiff_t>(c))) [[unlikely]] {
    // A missing diagonal: the sponge's tunnels, which the rings mostly settle.
    if (!kRings || !plane_.ringsJoin(h.cells, static_cast<int32_t>(c))) {
      lane.pending = j;
      return Exit::kSlowDraw;
    }
  }
  h.cost += rule.expected;
  *h.removed++ = static_cast<int32_t>(c);
  if (removeCandidate<kSealed>(tables_.neighbour, h.cells, h.candidates, h.size, j,
                               static_cast<std::ptrdiff_t>(c), sy, sz)) [[unlikely]] {
    return Exit::kCavity;
  }
  return Exit::kContinue;
}

template <bool kSealed, bool kRings>
__attribute__((noinline)) DisassemblySampler::Exit DisassemblySampler::runFast(Lane& lane,
                                                                               int32_t total) {
  Hot h(lane, total);
  const std::ptrdiff_t sy = layout_.faceStride(2);
  const std::ptrdiff_t sz = layout_.faceStride(4);
  Exit exit = Exit::kContinue;
  while (exit == Exit::kContinue) exit = stepFast<kSealed, kRings>(h, lane, sy, sz);
  h.store(lane);
  return exit;
}

template <bool kSealed, bool kRings>
__attribute__((noinline)) void DisassemblySampler::runFastPair(Lane& a, Lane& b, int32_t total,
                                                               Exit& exitA, Exit& exitB) {
  // Two samples stepped in turn: their chains of loads (draw, candidate, cell, table, count)
  // are independent, so one core overlaps them. Stops when either needs the slow path. On the
  // hand two take 20 % less time per removal than one; four, whose state no longer fits in
  // registers, take more than two. The two states are named, not an array, for the same
  // reason: as an array they stay in memory.
  Hot ha(a, total);
  Hot hb(b, total);
  const std::ptrdiff_t sy = layout_.faceStride(2);
  const std::ptrdiff_t sz = layout_.faceStride(4);
  Exit ea = Exit::kContinue;
  Exit eb = Exit::kContinue;
  for (;;) {
    ea = stepFast<kSealed, kRings>(ha, a, sy, sz);
    if (ea != Exit::kContinue) break;
    eb = stepFast<kSealed, kRings>(hb, b, sy, sz);
    if (eb != Exit::kContinue) break;
  }
  ha.store(a);
  hb.store(b);
  exitA = ea;  // written once: a reference would be stored to at every step
  exitB = eb;
}

bool DisassemblySampler::resume(Lane& lane, Exit exit) {
  switch (exit) {
    case Exit::kContinue:
      return true;
    case Exit::kDone:
      SWARMBUILD_DEMAND(!std::isnan(lane.cost), "a removable cube has 1 to 3 occupied neighbours");
      return false;
    case Exit::kStuck:
      lane.stuck = true;
      return false;
    case Exit::kSlowDraw:
      if (!stepSlowly(lane)) {
        lane.stuck = true;
        return false;
      }
      return true;
    case Exit::kCavity:
      openAround(lane, lane.removed[static_cast<std::size_t>(lane.steps - 1)]);
      return true;
  }
  return false;
}

DisassemblySampler::Exit DisassemblySampler::runFastOnce(Lane& lane, int32_t total) {
  const bool sealed = snapshot_->sealed();
  if (sealed && ringsInLoop_) return runFast<true, true>(lane, total);
  if (sealed) return runFast<true, false>(lane, total);
  if (ringsInLoop_) return runFast<false, true>(lane, total);
  return runFast<false, false>(lane, total);
}

void DisassemblySampler::run(Lane& lane, int32_t total) {
  while (resume(lane, runFastOnce(lane, total))) {
  }
}

void DisassemblySampler::runFastPairOnce(Lane& a, Lane& b, int32_t total, Exit& exitA,
                                         Exit& exitB) {
  const bool sealed = snapshot_->sealed();
  if (sealed && ringsInLoop_) return runFastPair<true, true>(a, b, total, exitA, exitB);
  if (sealed) return runFastPair<true, false>(a, b, total, exitA, exitB);
  if (ringsInLoop_) return runFastPair<false, true>(a, b, total, exitA, exitB);
  runFastPair<false, false>(a, b, total, exitA, exitB);
}

void DisassemblySampler::runPair(Lane& a, Lane& b, int32_t total) {
  bool liveA = true;
  bool liveB = true;
  while (liveA && liveB) {
    Exit exitA = Exit::kContinue;
    Exit exitB = Exit::kContinue;
    runFastPairOnce(a, b, total, exitA, exitB);
    liveA = resume(a, exitA);
    liveB = resume(b, exitB);
  }
  if (liveA) run(a, total);
  if (liveB) run(b, total);
}

bool DisassemblySampler::stepSlowly(Lane& lane) {
  // The rest of a step whose draw, lane.pending, the hot loop did not settle: the same draws
  // and tests as runFast, with the planes, the search and refused cubes, now without
  // replacement.
  uint8_t* cells = lane.cells.data();
  AccessibleCube* candidates = lane.candidates.data();
  auto untested = static_cast<uint64_t>(lane.size);
  std::size_t j = lane.pending;  // not settled by the hot loop's tests, or refused
  // Without the rings in the loop, a fresh draw has not been given them yet.
  const bool byRings = !ringsInLoop_ && candidates[j].contacts() == 0 &&
                       plane_.ringsJoin(cells, candidates[j].cell());
  ringDraws_ += byRings ? 1 : 0;
  while (!byRings && !testSlowly(lane, j)) {
    // Not removable: swapped to the tail, so that the next draw is uniform over the rest.
    --untested;
    std::swap(candidates[j], candidates[untested]);
    if (untested == 0) return false;
    j = lane.rng.uniformBelow(untested);
    if (candidates[j].contacts() == 0 && quicklyJoined(cells, candidates[j].cell())) break;
  }
  const int32_t c = candidates[j].cell();
  lane.cost += tables_.rules[cells[c] & sample_cell::kMask].expected;
  lane.removed[static_cast<std::size_t>(lane.steps++)] = c;
  auto size = static_cast<std::size_t>(lane.size);
  const bool opens = removeCandidate<true>(tables_.neighbour, cells, &candidates->bits, size, j, c,
                                           layout_.faceStride(2), layout_.faceStride(4));
  lane.size = static_cast<int32_t>(size);
  if (opens) openAround(lane, c);
  return true;
}

void DisassemblySampler::openAround(Lane& lane, int32_t removedCell) {
  for (int32_t d : layout_.faceStrides()) {
    if (sample_cell::isSealed(lane.cells[removedCell + d])) openSealed(lane, removedCell + d);
  }
}

void DisassemblySampler::openSealed(Lane& lane, int32_t first) {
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
        lane.candidates[static_cast<std::size_t>(lane.size++)] = AccessibleCube::of(n);
      } else if (sample_cell::isSealed(b)) {
        cells[n] = static_cast<uint8_t>(b & ~sample_cell::kFlag);
        lane.opened.push_back(n);
        flood_.push_back(n);
      }
    }
  }
}

SequenceSample DisassemblySampler::finish(Lane& lane, bool recordOrder) {
  SequenceSample out;
  const int32_t steps = lane.steps;
  out.steps = steps;
  out.cost = lane.cost;
  removals_ += static_cast<uint64_t>(steps);
  gridRemovals_ += static_cast<uint64_t>(steps);
  if (!ringsInLoop_ && gridRemovals_ >= 1024 && ringDraws_ * 50 > gridRemovals_) {
    ringsInLoop_ = true;
  }
  const std::vector<uint8_t>& snap = snapshot_->cells();
  if (!lane.stuck) {
    out.status = PlanStatus::kOk;
    out.first = layout_.cell(lane.removed[static_cast<std::size_t>(steps - 1)]);
    const int32_t last = lane.removed[static_cast<std::size_t>(steps - 1)];
    out.firstConfiguration = sample_cell::kFaceCount[lane.cells[last] & sample_cell::kMask];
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
  // Undo what the sample changed, or copy the snapshot back when that is cheaper: the copy
  // moves tens of bytes per instruction, the undo writes seven bytes per removal, so the copy
  // wins once the removals are a thirtieth of the cells (the whole hand: about 3 % faster). Every
  // cell the sample wrote is a removed cube, a face neighbour of one, an opened cell or a candidate
  // left over by a stuck sample; each goes back to its snapshot byte.
  if (static_cast<std::size_t>(steps) * 32 >= lane.cells.size()) {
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

void DisassemblySampler::setRates(const AttachmentRates& rates) {
  for (std::size_t mask = 0; mask < tables_.rules.size(); ++mask) {
    const int k = sample_cell::kFaceCount[mask];
    tables_.rules[mask].expected =
        k >= 1 && k <= 3 ? rates.expectedTime(k) : std::numeric_limits<double>::quiet_NaN();
  }
}

void DisassemblySampler::sampleBatch(std::span<Rng> rngs, const AttachmentRates& rates,
                                     std::span<SequenceSample> out) {
  SWARMBUILD_DEMAND(rngs.size() == out.size(), "sampleBatch: one result per generator");
  const int32_t total = snapshot_->remaining();
  if (total == 0) {
    for (SequenceSample& s : out) s = completeSample();
    return;
  }
  setRates(rates);
  std::size_t l = 0;
  for (; l + 1 < rngs.size(); l += 2) {
    start(lanes_[0], rngs[l]);
    start(lanes_[1], rngs[l + 1]);
    runPair(lanes_[0], lanes_[1], total);
    out[l] = finish(lanes_[0], false);
    out[l + 1] = finish(lanes_[1], false);
  }
  if (l < rngs.size()) {
    start(lanes_[0], rngs[l]);
    run(lanes_[0], total);
    out[l] = finish(lanes_[0], false);
  }
}

SequenceSample DisassemblySampler::sample(Rng& rng, const AttachmentRates& rates,
                                          bool recordOrder) {
  const int32_t total = snapshot_->remaining();
  if (total == 0) return completeSample();
  setRates(rates);
  start(lanes_[0], rng);
  run(lanes_[0], total);
  return finish(lanes_[0], recordOrder);
}

}  // namespace swarmbuild
