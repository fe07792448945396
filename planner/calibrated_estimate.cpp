#include "planner/calibrated_estimate.hpp"

#include "planner/random.hpp"
#include "planner/sequence_generator.hpp"

#include <boost/math/special_functions/gamma.hpp>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <limits>
#include <numeric>
#include <optional>
#include <utility>
#include <vector>

namespace swarmbuild {

namespace {

// The sites one state of a walk offers: every empty target cell that is insertable, touches a
// cube or the ground, and whose cube would not close a run of empty target cells along an
// axis against a cube (the run's last cell would lie between two cubes and could never be
// filled), counted by configuration k.
class SiteCounter {
 public:
  void reset(const AssemblyState& state) {
    layout_ = &state.layout();
    const std::vector<CellState>& s = state.states();
    const auto size = static_cast<std::size_t>(layout_->size());
    occupied_.assign(size, 0);
    empty_.assign(size, 0);
    k_.assign(size, 0);
    position_.assign(size, 0);
    for (auto& m : members_) m.clear();
    remaining_ = 0;
    targetCells_.clear();
    for (std::size_t i = 0; i < size; ++i) {
      occupied_[i] = (s[i] == CellState::kGround || s[i] == CellState::kFixed) ? 1 : 0;
      if (s[i] == CellState::kRemaining) {
        empty_[i] = 1;
        ++remaining_;
        targetCells_.push_back(static_cast<int32_t>(i));
      }
    }
    if (offsets_.empty()) {
      // Every cell within two face steps: the cells whose site status a placement can change.
      std::vector<int32_t> o{0};
      for (int d = 0; d < 6; ++d) {
        o.push_back(layout_->faceStride(d));
        for (int e = 0; e < 6; ++e) o.push_back(layout_->faceStride(d) + layout_->faceStride(e));
      }
      std::sort(o.begin(), o.end());
      o.erase(std::unique(o.begin(), o.end()), o.end());
      offsets_ = std::move(o);
    }
    for (int32_t i : targetCells_) update(i);
  }

  // Rebuilds the offsets when a walk on another layout starts.
  void forgetLayout() { offsets_.clear(); }

  void place(int32_t c) {
    --remaining_;
    occupied_[static_cast<std::size_t>(c)] = 1;
    empty_[static_cast<std::size_t>(c)] = 0;
    for (int32_t o : offsets_) {
      const int32_t i = c + o;
      if (i >= 0 && i < layout_->size()) update(i);
    }
    // The cells whose runs of empty target cells the cube now ends.
    for (int d = 0; d < 6; ++d) {
      const int32_t step = layout_->faceStride(d);
      for (int32_t j = c + step; empty_[static_cast<std::size_t>(j)] != 0; j += step) update(j);
    }
  }

  /// Sites of configuration k (1..3), in no particular order.
  const std::vector<int32_t>& sites(int k) const {
    return members_[static_cast<std::size_t>(k - 1)];
  }
  int count(int k) const { return static_cast<int>(sites(k).size()); }
  /// Every empty target cell that is insertable and touches something, closing a run or not,
  /// with its k (the fallback when every cell left would close one).
  void legalCells(std::vector<std::pair<int32_t, int>>& out) const {
    out.clear();
    for (int32_t i : targetCells_) {
      if (empty_[static_cast<std::size_t>(i)] == 0) continue;
      int k = 0;
      bool insertable = true;
      for (int axis = 0; axis < 3 && insertable; ++axis) {
        const bool a = occupied_[static_cast<std::size_t>(i + layout_->faceStride(2 * axis))] != 0;
        const bool b =
            occupied_[static_cast<std::size_t>(i + layout_->faceStride(2 * axis + 1))] != 0;
        insertable = !(a && b);
        k += (a ? 1 : 0) + (b ? 1 : 0);
      }
      if (insertable && k > 0) out.emplace_back(i, k);
    }
  }
  /// Whether site c may be promoted beside the sites of `set`: each stays insertable with the
  /// others filled, and no line holds only empty target cells between two of them, or
  /// between one of them and a cube (the planner's joint safety, JointSiteSet, less its
  /// reachability and completion tests).
  bool compatible(int32_t c, std::span<const int32_t> set) const {
    const auto filled = [&](int32_t i) {
      return occupied_[static_cast<std::size_t>(i)] != 0 ||
             std::find(set.begin(), set.end(), i) != set.end();
    };
    for (int axis = 0; axis < 3; ++axis) {
      const int32_t step = layout_->faceStride(2 * axis);
      const int32_t back = layout_->faceStride(2 * axis + 1);
      if (filled(c + step) && filled(c + back)) return false;
      for (int32_t w : set) {
        if ((w == c + step && filled(c + 2 * step)) || (w == c + back && filled(c + 2 * back))) {
          return false;  // c would wedge w
        }
      }
    }
    for (int d = 0; d < 6; ++d) {
      const int32_t step = layout_->faceStride(d);
      int32_t j = c + step;
      if (filled(j) || empty_[static_cast<std::size_t>(j)] == 0) continue;
      while (empty_[static_cast<std::size_t>(j)] != 0 && !filled(j)) j += step;
      if (filled(j)) return false;
    }
    return true;
  }
  /// Target cells not built yet.
  int remaining() const { return remaining_; }
  /// 1 for the cells a cube or the ground fills, else 0.
  const std::vector<uint8_t>& occupied() const { return occupied_; }
  /// Whether target cell i is not built yet.
  bool isEmpty(int32_t i) const { return empty_[static_cast<std::size_t>(i)] != 0; }
  /// k of cell i if it is a site now, else 0 (built, not a target cell, or not a site).
  int siteConfigurationOf(int32_t i) const { return k_[static_cast<std::size_t>(i)]; }

 private:
  void update(int32_t i) {
    const auto u = static_cast<std::size_t>(i);
    int k = 0;
    if (empty_[u] != 0) k = siteConfiguration(i);
    if (k_[u] == k) return;
    if (k_[u] != 0) {
      // Swap-remove from its class.
      std::vector<int32_t>& m = members_[static_cast<std::size_t>(k_[u] - 1)];
      const int32_t last = m.back();
      m[position_[u]] = last;
      position_[static_cast<std::size_t>(last)] = position_[u];
      m.pop_back();
    }
    k_[u] = static_cast<uint8_t>(k);
    if (k != 0) {
      std::vector<int32_t>& m = members_[static_cast<std::size_t>(k - 1)];
      position_[u] = static_cast<uint32_t>(m.size());
      m.push_back(i);
    }
  }

  // k of the empty target cell i if it is a site, else 0.
  int siteConfiguration(int32_t i) const {
    int k = 0;
    for (int axis = 0; axis < 3; ++axis) {
      const bool a = occupied_[static_cast<std::size_t>(i + layout_->faceStride(2 * axis))] != 0;
      const bool b =
          occupied_[static_cast<std::size_t>(i + layout_->faceStride(2 * axis + 1))] != 0;
      if (a && b) return 0;  // not insertable
      k += (a ? 1 : 0) + (b ? 1 : 0);
    }
    if (k == 0) return 0;  // touches nothing
    for (int d = 0; d < 6; ++d) {
      // The run of empty target cells from i's neighbour on: a cube at i would close it if a
      // cube ends it, and its last cell could never be filled.
      const int32_t step = layout_->faceStride(d);
      int32_t j = i + step;
      if (empty_[static_cast<std::size_t>(j)] == 0) continue;
      while (empty_[static_cast<std::size_t>(j)] != 0) j += step;
      if (occupied_[static_cast<std::size_t>(j)] != 0) return 0;
    }
    return k;
  }

  const GridLayout* layout_ = nullptr;
  std::vector<uint8_t> occupied_;
  std::vector<uint8_t> empty_;  // target cells not built yet
  std::vector<uint8_t> k_;      // configuration of each site, 0 for a cell that is not one
  std::vector<int32_t> targetCells_;
  std::vector<int32_t> offsets_;
  std::vector<uint32_t> position_;  // of each site in its class's list
  std::array<std::vector<int32_t>, 3> members_;
  int remaining_ = 0;
};

// One sampled assembly order of a path: the cells of the rest of the assembly in the order a
// sample of the planner's sampler builds them, each with E[k] for the k it has there.
struct SampledOrder {
  std::vector<int32_t> cells;
  std::vector<double> costOfRank;  // E[k] of each remaining target cell (by its rank) here
  std::size_t head = 0;            // cells before it are built
  std::size_t cursor = 0;          // where a simulated stage looks for its next site
  double remaining = 0;            // the summed E[k] of the cells not built yet

  // Empty, for a state with `remainingCount` target cells left.
  void clear(std::size_t remainingCount) {
    cells.clear();
    costOfRank.assign(remainingCount, 0);
    head = 0;
    remaining = 0;
  }
};

// Sampled assembly orders per simulated path: the coverage barely changes from 4 to 16
// (docs/estimator.md), and each costs one sample of the planner's sampler per path and stage.
constexpr std::size_t kOrdersPerPath = 4;

// A path draws its orders again from its own state each time it has built this share of what
// was left when it last drew them (after every cube once fewer than 1 / 0.015 are left, until
// the sampled stages below take over): the planner draws fresh samples at every stage, and
// orders drawn long ago score the candidates by a past the path no longer has. Drawn once per
// path, the mimic built the arch with case 2 more slowly than the planner does
// (docs/estimator.md). At 1.5 % instead of 3 %, the arch with case 2 (seeds 1-40) had 91.1 %
// of its stages inside the interval instead of 89.2 %, and took 1.4 times as long.
constexpr double kRedrawShare = 0.015;

// Once fewer cubes than this are left, a path's stages are the planner's own: S samples of its
// sampler from the path's state, their first cells the candidates. Late in an assembly the site
// rule of SiteCounter counts cells that are no sample's first cell (on the vault with 10-15
// cubes left, 7.1 against the 5.6 candidates the planner finds), and with fewer than N sites
// those decide the rate. The samples are then small. Twice as many sampled stages made the arch
// with case 2 take 1.75 times as long, for 1.6 points more of its stages inside the interval.
constexpr int kSampledStages = 34;

// The number of places a stage fills: min(N, sites offered), each kept with probability `keep`
// (at least one).
int keptPlaces(int sites, int offered, double keep, Rng& rng) {
  int places = std::min(sites, offered);
  if (keep < 1) {
    int kept = 0;
    for (int a = 0; a < places; ++a) kept += rng.uniform01() < keep ? 1 : 0;
    places = std::max(std::min(places, 1), kept);
  }
  return places;
}

// One stage of the simulated process: the summed rate of the promoted sites and the cell the
// arrival fills (-1 if no site exists).
struct SimulatedStage {
  double rate = 0;
  int32_t filled = -1;
};

// Ranks the (score, cell) `candidates` as the heuristic does (the least score first for the
// quickest; the others do not look at the cost, so the places go to candidates at random),
// promotes the first `places` that stay jointly safe with those before them
// (SiteCounter::compatible), and the arrival fills one in proportion to its rate.
SimulatedStage rankPromoteAndArrive(const SiteCounter& sites,
                                    std::vector<std::pair<double, int32_t>>& candidates, int places,
                                    SiteHeuristic heuristic, const AttachmentRates& rates,
                                    std::vector<int32_t>& promoted, Rng& rng) {
  if (heuristic == SiteHeuristic::kQuickest) {
    std::stable_sort(candidates.begin(), candidates.end(),
                     [](const auto& x, const auto& y) { return x.first < y.first; });
  } else {
    for (std::size_t a = 0; a < candidates.size(); ++a) {
      std::swap(candidates[a], candidates[a + rng.uniformBelow(candidates.size() - a)]);
    }
  }
  SimulatedStage out;
  promoted.clear();
  for (std::size_t a = 0; a < candidates.size() && static_cast<int>(promoted.size()) < places;
       ++a) {
    const int32_t c = candidates[a].second;
    if (sites.siteConfigurationOf(c) != 0 && sites.compatible(c, promoted)) promoted.push_back(c);
  }
  for (int32_t c : promoted) out.rate += rates.rate(sites.siteConfigurationOf(c));
  if (out.rate <= 0) return out;
  double u = rng.uniform01() * out.rate;
  out.filled = promoted.back();
  for (int32_t c : promoted) {
    u -= rates.rate(sites.siteConfigurationOf(c));
    if (u < 0) {
      out.filled = c;
      break;
    }
  }
  return out;
}

// The planner's stage, mimicked on a path's sampled orders. The planner's candidates are the
// first cells of its samples, and the quickest heuristic promotes those whose samples cost
// least. Here the candidates are the first sites not built yet of the path's orders (the order
// with the least E[k] left first), then their second ones, and so on, until there are as many
// as the planner found at this stage (`candidateCount`); each is scored by the serial cost of
// its order's cells not built yet with it built first at its present k. The planner promotes
// min(N, sites) of the best (of random ones for the other heuristics), each place kept with
// probability `keep` (at least one): the share of places the planner has filled so far (joint
// safety and the few candidates that sampling finds promote fewer). The arrival fills one
// promoted site in proportion to its rate.
SimulatedStage simulateStage(const SiteCounter& sites, std::vector<SampledOrder>& orders,
                             std::vector<std::size_t>& ranking, int candidateCount,
                             const std::vector<int32_t>& rank,
                             std::vector<std::pair<double, int32_t>>& candidates, double keep,
                             const PlannerConfig& planner, const AttachmentRates& rates,
                             std::vector<int32_t>& promoted, Rng& rng) {
  const int total = sites.count(1) + sites.count(2) + sites.count(3);
  const int places = keptPlaces(planner.sites, total, keep, rng);
  ranking.resize(orders.size());
  for (std::size_t o = 0; o < orders.size(); ++o) {
    SampledOrder& order = orders[o];
    while (order.head < order.cells.size() && !sites.isEmpty(order.cells[order.head])) {
      ++order.head;
    }
    ranking[o] = o;
  }
  std::stable_sort(ranking.begin(), ranking.end(), [&](std::size_t a, std::size_t b) {
    return orders[a].remaining < orders[b].remaining;
  });
  // Candidates: the orders' first sites, then their next ones, best order first, until there
  // are as many as the planner found; each scored by the serial cost of the order it came
  // from with it built first.
  candidates.clear();
  const auto wanted = static_cast<std::size_t>(std::max(places, candidateCount));
  // Each order's next site is looked for from past the last one taken (its cursor).
  for (SampledOrder& order : orders) order.cursor = order.head;
  bool more = true;
  while (more && candidates.size() < wanted) {
    more = false;
    for (std::size_t o : ranking) {
      if (candidates.size() == wanted) break;
      SampledOrder& order = orders[o];
      for (std::size_t a = order.cursor; a < order.cells.size(); ++a) {
        const int32_t c = order.cells[a];
        const int k = sites.siteConfigurationOf(c);
        if (k == 0) continue;
        order.cursor = a + 1;
        more = true;
        if (std::find_if(candidates.begin(), candidates.end(),
                         [&](const auto& x) { return x.second == c; }) != candidates.end()) {
          break;
        }
        const double score =
            order.remaining -
            order.costOfRank[static_cast<std::size_t>(rank[static_cast<std::size_t>(c)])] +
            rates.expectedTime(k);
        candidates.emplace_back(score, c);
        break;
      }
    }
  }
  return rankPromoteAndArrive(sites, candidates, places, planner.heuristic, rates, promoted, rng);
}

// A stage of the last kSampledStages: S samples of the sampler `generator` (reset to the
// path's state) drawn from `seed`, their first cells the candidates, ranked as the planner
// ranks them (the least mean cost first for the quickest heuristic, else at random), and
// min(N, candidates) places filled. No place is dropped at the share `keep` of the other
// stages: the shortfall that share stands for is joint safety, which rankPromoteAndArrive
// checks, and counted twice it made the interval of the wall with the experimental rates hold
// the truth at 90.4 % of stages instead of 95.4 %.
SimulatedStage simulateSampledStage(const SiteCounter& sites, SequenceGenerator& generator,
                                    const GridLayout& layout, uint64_t seed,
                                    std::vector<std::pair<double, int32_t>>& candidates,
                                    std::vector<int>& counts, const PlannerConfig& planner,
                                    const AttachmentRates& rates, std::vector<int32_t>& promoted,
                                    Rng& rng) {
  candidates.clear();
  counts.clear();
  for (int j = 0; j < planner.samples; ++j) {
    Rng sampleRng(deriveSeed(seed, static_cast<uint64_t>(j)));
    const SequenceSample sample = generator.sample(sampleRng, rates);
    if (sample.status != PlanStatus::kOk) continue;
    const int32_t c = layout.index(sample.first);
    const auto at = std::find_if(candidates.begin(), candidates.end(),
                                 [&](const auto& x) { return x.second == c; });
    if (at == candidates.end()) {
      candidates.emplace_back(sample.cost, c);
      counts.push_back(1);
    } else {
      at->first += sample.cost;
      ++counts[static_cast<std::size_t>(at - candidates.begin())];
    }
  }
  for (std::size_t a = 0; a < candidates.size(); ++a) candidates[a].first /= counts[a];
  const int places = std::min(planner.sites, static_cast<int>(candidates.size()));
  return rankPromoteAndArrive(sites, candidates, places, planner.heuristic, rates, promoted, rng);
}

// P(T <= t) for the equal mixture of the gamma laws with these shapes and scales.
double mixtureCdf(const std::vector<double>& shape, const std::vector<double>& scale, double t) {
  double p = 0;
  for (std::size_t j = 0; j < shape.size(); ++j) p += boost::math::gamma_p(shape[j], t / scale[j]);
  return p / static_cast<double>(shape.size());
}

double mixtureQuantile(const std::vector<double>& shape, const std::vector<double>& scale,
                       double p) {
  double lo = std::numeric_limits<double>::max(), hi = 0;
  for (std::size_t j = 0; j < shape.size(); ++j) {
    const double q = boost::math::gamma_p_inv(shape[j], p) * scale[j];
    lo = std::min(lo, q);
    hi = std::max(hi, q);
  }
  // The mixture's quantile lies between its components' quantiles.
  for (int iteration = 0; iteration < 100 && hi - lo > 1e-9 * hi; ++iteration) {
    const double mid = 0.5 * (lo + hi);
    (mixtureCdf(shape, scale, mid) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace

struct CalibratedEstimator::Workspace {
  const GridLayout* layout = nullptr;
  std::vector<std::pair<int32_t, int>> loose;          // scratch of the fallback
  std::vector<SampledOrder> orders;                    // a path's sampled orders
  std::vector<std::size_t> ranking;                    // scratch of a simulated stage
  std::vector<int32_t> promoted;                       // scratch of a simulated stage
  std::vector<std::pair<double, int32_t>> candidates;  // scratch of a simulated stage
  std::vector<int32_t> rank;                           // of each remaining target cell, else -1
  std::vector<uint8_t> occupied;                       // the state's cubes and ground
  std::vector<Cell> built;                             // a path's placements
  std::vector<int> counts;                             // samples per candidate, sampled stage
  std::optional<AssemblyState> walk;                   // a path's state, in the sampled stages
  std::optional<StageSnapshot> walkSnapshot;           // the generator's start, from walk
  double places = 0;      // min(N, sites offered), summed over the stages seen
  double promotions = 0;  // sites promoted, summed
  SiteCounter counter;
  std::unique_ptr<SequenceGenerator> generator;
};

CalibratedEstimator::CalibratedEstimator(CalibratedEstimateConfig config)
    : config_(config), workspace_(std::make_unique<Workspace>()) {
  config_.validate();
}

CalibratedEstimator::~CalibratedEstimator() = default;
CalibratedEstimator::CalibratedEstimator(CalibratedEstimator&&) noexcept = default;
CalibratedEstimator& CalibratedEstimator::operator=(CalibratedEstimator&&) noexcept = default;

CalibratedEstimate CalibratedEstimator::estimate(const AssemblyState& state,
                                                 std::span<const Candidate> sites,
                                                 int candidateCount, const PlannerConfig& planner,
                                                 const AttachmentRates& rates, uint64_t seed) {
  CalibratedEstimate e;
  if (sites.empty() || state.complete()) return e;
  double firstRate = 0;
  for (const Candidate& c : sites) firstRate += rates.rate(std::clamp(c.configuration, 1, 3));

  Workspace& ws = *workspace_;
  if (ws.layout != &state.layout()) ws.counter.forgetLayout();
  ws.layout = &state.layout();

  // Each simulated path's time left is a sum of exponential waits, one per stage, whose rates
  // the path's states fix (the jump chain of a Gillespie process is independent of its waits):
  // its mean and variance are exact for that path, and its law is matched by a gamma of the
  // same moments.
  ws.counter.reset(state);
  ws.places +=
      std::min<int>(planner.sites, ws.counter.count(1) + ws.counter.count(2) + ws.counter.count(3));
  ws.promotions += static_cast<double>(sites.size());
  const double keep = std::min(1.0, (ws.promotions + 1) / (ws.places + 1));

  if (!ws.generator) ws.generator = std::make_unique<SequenceGenerator>(StageSnapshot(state));
  const GridLayout& layout = state.layout();
  {
    const std::vector<CellState>& s = state.states();
    ws.rank.assign(s.size(), -1);
    int32_t n = 0;
    for (std::size_t i = 0; i < s.size(); ++i) {
      if (s[i] == CellState::kRemaining) ws.rank[i] = n++;
    }
  }
  const std::size_t remainingCount = state.remainingCount();
  ws.orders.resize(kOrdersPerPath);

  std::vector<double> shape, scale;
  for (int j = 0; j < config_.paths; ++j) {
    Rng rng(deriveSeed(seed, static_cast<uint64_t>(j)));
    ws.counter.reset(state);
    double mean = 1.0 / firstRate;
    double variance = mean * mean;
    // The first arrival fills one of the published sites, in proportion to its rate.
    double u = rng.uniform01() * firstRate;
    std::size_t first = 0;
    while (first + 1 < sites.size()) {
      u -= rates.rate(std::clamp(sites[first].configuration, 1, 3));
      if (u < 0) break;
      ++first;
    }
    // The path's orders: samples of the planner's sampler, from the path's own streams, with
    // the E[k] each cell has in each. They are drawn again from the path's state each time a
    // share of what was left when they were drawn has been built.
    const uint64_t orderSeed = deriveSeed(deriveSeed(seed, "orders"), static_cast<uint64_t>(j));
    std::vector<Cell>& built = ws.built;
    built.clear();
    int draws = 0;
    const auto drawOrders = [&](const AssemblyState& from) {
      const StageSnapshot fromSnapshot(from);
      ws.generator->reset(fromSnapshot);
      ws.occupied = ws.counter.occupied();
      for (std::size_t o = 0; o < ws.orders.size(); ++o) {
        SampledOrder& order = ws.orders[o];
        Rng orderRng(deriveSeed(deriveSeed(orderSeed, static_cast<uint64_t>(o)),
                                static_cast<uint64_t>(draws)));
        const SequenceSample sample = ws.generator->sample(orderRng, rates, /*recordOrder=*/true);
        if (sample.status != PlanStatus::kOk) continue;  // keep the order drawn before
        order.clear(remainingCount);
        for (const Cell& cell : sample.order) {
          const int32_t c = layout.index(cell);
          int k = 0;
          for (int d = 0; d < 6; ++d)
            k += ws.occupied[static_cast<std::size_t>(c + layout.faceStride(d))];
          const double cost = rates.expectedTime(std::clamp(k, 1, 3));
          order.cells.push_back(c);
          order.costOfRank[static_cast<std::size_t>(ws.rank[static_cast<std::size_t>(c)])] = cost;
          order.remaining += cost;
          ws.occupied[static_cast<std::size_t>(c)] = 1;
        }
        for (int32_t c : order.cells) ws.occupied[static_cast<std::size_t>(c)] = 0;
      }
      ++draws;
    };
    for (SampledOrder& order : ws.orders) order.clear(remainingCount);
    if (remainingCount > static_cast<std::size_t>(kSampledStages)) drawOrders(state);
    std::size_t builtAtDraw = 0;
    const auto place = [&](int32_t c) {
      ws.counter.place(c);
      built.push_back(layout.cell(c));
      const auto r = static_cast<std::size_t>(ws.rank[static_cast<std::size_t>(c)]);
      for (SampledOrder& order : ws.orders) order.remaining -= order.costOfRank[r];
      const auto left = static_cast<std::size_t>(ws.counter.remaining());
      if (left > 0 && left < static_cast<std::size_t>(kSampledStages)) {
        // A sampled stage comes next: the generator starts from the path's state.
        ws.walkSnapshot.reset();
        ws.walk.emplace(state.withFilled(built));
        ws.walkSnapshot.emplace(*ws.walk);
        ws.generator->reset(*ws.walkSnapshot);
      } else if (left > 1 && static_cast<double>(built.size() - builtAtDraw) >=
                                 std::max(1.0, kRedrawShare * static_cast<double>(remainingCount -
                                                                                  builtAtDraw))) {
        builtAtDraw = built.size();
        drawOrders(state.withFilled(built));
      }
    };
    place(layout.index(sites[first].cell));
    const uint64_t stageSeed = deriveSeed(deriveSeed(seed, "stages"), static_cast<uint64_t>(j));
    while (ws.counter.remaining() > 0) {
      const SimulatedStage stage =
          ws.counter.remaining() < kSampledStages
              ? simulateSampledStage(ws.counter, *ws.generator, layout,
                                     deriveSeed(stageSeed, static_cast<uint64_t>(built.size())),
                                     ws.candidates, ws.counts, planner, rates, ws.promoted, rng)
              : simulateStage(ws.counter, ws.orders, ws.ranking, candidateCount, ws.rank,
                              ws.candidates, keep, planner, rates, ws.promoted, rng);
      if (stage.filled < 0) {
        // Every cell left would close a run (the orders led the walk where the planner's would
        // not go): take the legal cells, the first N of a random order.
        ws.counter.legalCells(ws.loose);
        if (ws.loose.empty()) break;  // a dead end of the walk: nothing can be placed
        const std::size_t m =
            std::min<std::size_t>(static_cast<std::size_t>(planner.sites), ws.loose.size());
        double rate = 0;
        for (std::size_t a = 0; a < m; ++a) {
          std::swap(ws.loose[a], ws.loose[a + rng.uniformBelow(ws.loose.size() - a)]);
          rate += rates.rate(ws.loose[a].second);
        }
        double pick = rng.uniform01() * rate;
        std::size_t chosen = 0;
        while (chosen + 1 < m && (pick -= rates.rate(ws.loose[chosen].second)) >= 0) ++chosen;
        mean += 1.0 / rate;
        variance += 1.0 / (rate * rate);
        place(ws.loose[chosen].first);
        continue;
      }
      mean += 1.0 / stage.rate;
      variance += 1.0 / (stage.rate * stage.rate);
      place(stage.filled);
    }
    shape.push_back(mean * mean / variance);
    scale.push_back(variance / mean);
  }
  if (shape.empty()) return e;
  e.expected = mixtureQuantile(shape, scale, 0.5);
  e.low = mixtureQuantile(shape, scale, 0.025);
  e.high = mixtureQuantile(shape, scale, 0.975);
  e.valid = true;
  return e;
}

}  // namespace swarmbuild
