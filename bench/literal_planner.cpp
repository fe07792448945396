#include "bench/literal_planner.hpp"

#include "planner/random.hpp"

#include <algorithm>
#include <deque>
#include <map>
#include <optional>
#include <utility>
#include <vector>

namespace swarmbuild::bench {
namespace {

// A dense occupancy grid with a one-cell margin; z == -1 is the ground layer.
class Structure {
 public:
  explicit Structure(const ShapeMap& target) {
    lo_ = target.bounds().min() - Eigen::Vector3i(1, 1, 0);
    const Eigen::Vector3i hi = target.bounds().max() + Eigen::Vector3i(1, 1, 1);
    nx_ = hi.x() - lo_.x() + 1;
    ny_ = hi.y() - lo_.y() + 1;
    nz_ = hi.z() + 2;  // z from -1
    cube_.assign(static_cast<std::size_t>(nx_ * ny_ * nz_), 0);
    visited_.assign(cube_.size(), 0);
  }
  int index(Cell c) const { return (c.x - lo_.x()) + nx_ * ((c.y - lo_.y()) + ny_ * (c.z + 1)); }
  Cell cell(int i) const {
    return {lo_.x() + i % nx_, lo_.y() + (i / nx_) % ny_, i / (nx_ * ny_) - 1};
  }
  bool occupied(Cell c) const { return c.z < 0 || cube_[static_cast<std::size_t>(index(c))]; }
  void set(Cell c, bool present) { cube_[static_cast<std::size_t>(index(c))] = present ? 1 : 0; }

  bool accessible(Cell c) const {
    for (int a = 0; a < 3; ++a) {
      if (occupied(c + kFaceOffsets[2 * a]) && occupied(c + kFaceOffsets[2 * a + 1])) return false;
    }
    return true;
  }

  // The paper's RemovingModuleDisconnectsStructure(module, structure), from scratch.
  bool removingDisconnects(Cell module, Rng& rng) {
    std::vector<int> neighbours;  // cube indices; -1 is the ground module
    for (const Cell& d : kFaceOffsets) {
      const Cell n = module + d;
      if (n.z < 0) {
        neighbours.push_back(-1);
      } else if (cube_[static_cast<std::size_t>(index(n))]) {
        neighbours.push_back(index(n));
      }
    }
    if (neighbours.size() == 1) return false;
    const std::size_t first = rng.uniformBelow(neighbours.size());
    const int start = neighbours[first];
    neighbours.erase(neighbours.begin() + static_cast<long>(first));
    set(module, false);
    ++stamp_;
    std::size_t connected = 1;
    std::deque<int> queue = {start};
    bool groundSeen = start == -1;
    if (start >= 0) visited_[static_cast<std::size_t>(start)] = stamp_;
    bool result = true;
    while (!queue.empty()) {
      const int current = queue.front();
      queue.pop_front();
      std::vector<int> next;
      if (current == -1) {
        // The ground plane is one module touching every cube of the bottom layer.
        for (int x = 0; x < nx_; ++x) {
          for (int y = 0; y < ny_; ++y) {
            const int i = x + nx_ * (y + ny_ * 1);
            if (cube_[static_cast<std::size_t>(i)]) next.push_back(i);
          }
        }
      } else {
        const Cell c = cell(current);
        for (const Cell& d : kFaceOffsets) {
          const Cell n = c + d;
          if (n.z < 0) {
            next.push_back(-1);
          } else if (cube_[static_cast<std::size_t>(index(n))]) {
            next.push_back(index(n));
          }
        }
      }
      for (int n : next) {
        if (n == -1) {
          if (groundSeen) continue;
          groundSeen = true;
        } else {
          if (visited_[static_cast<std::size_t>(n)] == stamp_) continue;
          visited_[static_cast<std::size_t>(n)] = stamp_;
        }
        queue.push_back(n);
        if (std::find(neighbours.begin(), neighbours.end(), n) != neighbours.end() &&
            ++connected == neighbours.size() + 1) {
          result = false;
          queue.clear();
          break;
        }
      }
    }
    set(module, true);
    return result;
  }

  int occupiedFaces(Cell c) const {
    int k = 0;
    for (const Cell& d : kFaceOffsets) k += occupied(c + d) ? 1 : 0;
    return k;
  }

 private:
  Eigen::Vector3i lo_;
  int nx_ = 0, ny_ = 0, nz_ = 0;
  std::vector<uint8_t> cube_;
  std::vector<uint32_t> visited_;
  uint32_t stamp_ = 0;
};

// Algorithm 1 as the paper writes it: a random remaining cube, retried until removable.
// Returns the cube removed last and the sequence's cost, or nullopt if stuck.
std::optional<std::pair<Cell, double>> literalSample(const ShapeMap& target,
                                                     const std::vector<uint8_t>& isAssembled,
                                                     const AttachmentRates& rates, Rng& rng,
                                                     LiteralRun& run) {
  Structure structure(target);
  std::vector<Cell> remaining;
  for (std::size_t i = 0; i < target.size(); ++i) {
    structure.set(target.cells()[i], true);
    if (!isAssembled[i]) remaining.push_back(target.cells()[i]);
  }
  double cost = 0;
  Cell last;
  uint64_t attempts = 0;
  const uint64_t limit = 1000 * (remaining.size() + 1) * (remaining.size() + 1);
  while (!remaining.empty() && attempts < limit) {
    const std::size_t pick = rng.uniformBelow(remaining.size());
    const Cell candidate = remaining[pick];
    ++attempts;
    ++run.draws;
    if (!structure.accessible(candidate) || structure.removingDisconnects(candidate, rng)) {
      continue;
    }
    structure.set(candidate, false);
    cost += rates.expectedTime(structure.occupiedFaces(candidate));
    last = candidate;
    remaining[pick] = remaining.back();
    remaining.pop_back();
    ++run.removals;
  }
  if (!remaining.empty()) return std::nullopt;
  return std::make_pair(last, cost);
}

}  // namespace

LiteralRun runLiteralSample(const ShapeMap& target, const AttachmentRates& rates, uint64_t seed) {
  LiteralRun run;
  Rng rng(seed);
  const std::vector<uint8_t> none(target.size(), 0);
  run.stuck = !literalSample(target, none, rates, rng, run).has_value();
  return run;
}

LiteralRun runLiteralAssembly(const ShapeMap& target, int samples, int sites,
                              const AttachmentRates& rates, uint64_t seed) {
  LiteralRun run;
  std::vector<Cell> assembled;
  std::vector<uint8_t> isAssembled(target.size(), 0);
  Rng arrivals(deriveSeed(seed, "literal-arrivals"));
  for (int stage = 0; static_cast<std::size_t>(stage) < target.size(); ++stage) {
    // Algorithm 2: S runs of Algorithm 1 on what remains.
    std::map<Cell, std::pair<int, double>> found;  // end cell -> (count, total cost)
    for (int j = 0; j < samples; ++j) {
      Rng rng(deriveSeed(deriveSeed(seed, static_cast<uint64_t>(stage)), static_cast<uint64_t>(j)));
      const auto sample = literalSample(target, isAssembled, rates, rng, run);
      if (!sample) continue;  // stuck
      const auto& [last, cost] = *sample;
      auto& [count, total] = found[last];
      ++count;
      total += cost;
    }
    if (found.empty()) {
      run.stuck = true;
      break;
    }
    // Quickest paths: the N lowest mean costs.
    std::vector<std::pair<double, Cell>> ranked;
    for (const auto& [cell, stats] : found) ranked.push_back({stats.second / stats.first, cell});
    std::stable_sort(ranked.begin(), ranked.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    ranked.resize(std::min<std::size_t>(ranked.size(), static_cast<std::size_t>(sites)));
    // Gillespie over the promoted sites.
    Structure built(target);
    for (const Cell& c : assembled) built.set(c, true);
    std::vector<double> rate;
    double sum = 0;
    for (const auto& site : ranked) {
      rate.push_back(rates.rate(built.occupiedFaces(site.second)));
      sum += rate.back();
    }
    run.totalTime += arrivals.exponential(sum);
    double pick = arrivals.uniform01() * sum;
    std::size_t chosen = 0;
    while (chosen + 1 < rate.size() && pick >= rate[chosen]) pick -= rate[chosen++];
    const Cell cell = ranked[chosen].second;
    assembled.push_back(cell);
    isAssembled[static_cast<std::size_t>(
        std::lower_bound(target.cells().begin(), target.cells().end(), cell) -
        target.cells().begin())] = 1;
    ++run.placements;
  }
  return run;
}

}  // namespace swarmbuild::bench
