#pragma once

#include "maps/cell.hpp"
#include "planner/assembly_state.hpp"
#include "planner/attachment_rates.hpp"
#include "planner/config_fields.hpp"
#include "planner/sequence_generator.hpp"
#include "planner/site_safety.hpp"
#include "planner/time_estimate.hpp"

#include <cstdint>
#include <memory>
#include <optional>
#include <string_view>
#include <vector>

namespace swarmbuild {

/// How promotion sites are chosen among the cells that sampling found (the paper's 4.3).
enum class SiteHeuristic {
  kQuickest,  ///< Lowest mean serial cost first (ties: more samples, then cell order).
  kMost,      ///< Most samples first (ties: lower mean cost, then cell order).
  kRandom,    ///< Uniformly at random among the cells found.
};

std::string_view toString(SiteHeuristic h);
/// Parses "quickest", "most" or "random"; throws Error naming the value otherwise.
SiteHeuristic parseSiteHeuristic(std::string_view text);

/// Parameters of Algorithm 2. Defaults are the paper's section 6.1 run.
struct PlannerConfig {
  int samples = 40;  ///< S: Algorithm 1 runs per stage, >= 1.
  int sites = 4;     ///< N: promotion sites chosen per stage, >= 1.
  SiteHeuristic heuristic = SiteHeuristic::kQuickest;
  /// Threads that sample in parallel, the caller included; 0: allowedCpus(). The results do
  /// not depend on it.
  int threads = 0;
  /// kJoint: the sites, with the outstanding ones, are jointly safe (DESIGN.md section 3);
  /// kNone: the paper's choice, each site safe on its own.
  SiteSafety siteSafety = SiteSafety::kJoint;

  /// Most sampling threads a planner takes.
  static constexpr int kMaxThreads = 256;

  /// Throws Error naming the flag and value when out of range.
  void validate() const { validateFields(*this); }

  /// The field list (planner/config_fields.hpp): flags, checks and summary keys come from it.
  template <class Self, class Visitor>
  static void visitFields(Self& self, Visitor& v) {
    v.field("samples", self.samples, "Algorithm 1 runs per stage (S)",
            checks::atLeast(1, "at least 1 sample"));
    v.field("sites", self.sites, "Promotion sites chosen per stage (N)",
            checks::atLeast(1, "at least 1 site"));
    v.choice("heuristic", self.heuristic, "Site selection: quickest, most or random",
             FieldChoice<SiteHeuristic>{parseSiteHeuristic, [](const SiteHeuristic& h) {
                                          return std::string(toString(h));
                                        }});
    v.choice("site-safety", self.siteSafety,
             "joint: the sites and every outstanding site are safe together, in any subset and "
             "order; none: the paper, each site safe on its own",
             FieldChoice<SiteSafety>{parseSiteSafety,
                                     [](const SiteSafety& s) { return std::string(toString(s)); }});
    v.field("threads", self.threads,
            "Sampling threads (0: one per CPU the process may use: its affinity, Slurm's "
            "SLURM_CPUS_PER_TASK); results do not depend on it",
            checks::between(0, kMaxThreads, fmt::format("0 (one per core) to {}", kMaxThreads)));
  }
};

/// A cell where some sampled sequence starts, with what sampling learnt about it.
struct Candidate {
  Cell cell;
  int configuration = 0;  ///< k the cube would have if assembled now.
  int count = 0;          ///< Samples that start (end, disassembling) here.
  double totalCost = 0;   ///< Sum of those samples' serial costs, seconds.
  double totalCostSquared = 0;
  double meanCost() const { return totalCost / count; }
};

/// One stage's result: every candidate found, the promoted sites and the time estimate.
struct StagePlan {
  PlanStatus status = PlanStatus::kOk;
  int samples = 0;
  int failedSamples = 0;              ///< Samples that got stuck.
  std::vector<Candidate> candidates;  ///< In cell order.
  std::vector<Candidate> sites;       ///< The promoted ones, in the heuristic's order.
  int outstanding = 0;                ///< Outstanding sites planned around (kJoint).
  int unsafeCandidates = 0;  ///< Candidates passed over because they were not jointly safe.
  int withdrawnSites = 0;    ///< Sites dropped because no completion was found with them.
  TimeEstimate estimate;
};

/// Work counters of a planner, summed over its stages (for benchmarks and reports).
struct PlannerStatistics {
  uint64_t samples = 0;
  uint64_t removals = 0;       ///< Algorithm 1 removal steps.
  uint64_t searchedCells = 0;  ///< Cells expanded by global connectivity searches.
};

/// Algorithm 2, the parallel stochastic assembly planner: S runs of Algorithm 1 from the
/// current state, counted per start cell, then N sites by the heuristic. Holds no planning
/// state between stages (only reusable scratch space and worker threads), so a new target or
/// new rates take effect at the next call. Deterministic for a seed, whatever the number of
/// threads: sample j of a stage draws from the stream deriveSeed(stageSeed, j), and samples
/// are combined in the order of j. Movable, not copyable; plan() must not be called from two
/// threads at once.
class SamplingPlanner {
 public:
  SamplingPlanner(PlannerConfig config, AttachmentRates rates);
  ~SamplingPlanner();
  SamplingPlanner(SamplingPlanner&&) noexcept;
  SamplingPlanner& operator=(SamplingPlanner&&) noexcept;

  const PlannerConfig& config() const { return config_; }
  const AttachmentRates& rates() const { return rates_; }
  void setRates(AttachmentRates rates) { rates_ = std::move(rates); }

  /// Plans one stage. kComplete when nothing remains; kStuck when every sample got stuck
  /// (a dead state: must never happen on a state the planner itself led to).
  ///
  /// With kJoint, `outstanding` are the sites published earlier and not yet confirmed, in a
  /// support order (they may be filled, or not, whatever is decided now): sampling starts
  /// from the state with them filled, and the new sites are chosen in the heuristic's order
  /// among the candidates that keep the whole set jointly safe (JointSiteSet), then
  /// certified by a completion with all of them filled. kNone ignores `outstanding`.
  ///
  /// `blocked` cells (where a dead robot stands) are never chosen as sites: they stay
  /// candidates, and sampling still counts them as cells to fill later.
  StagePlan plan(const AssemblyState& state, uint64_t stageSeed,
                 const std::vector<Cell>& outstanding = {},
                 const std::vector<Cell>& blocked = {}) const;

  /// Threads plan() samples with.
  int threads() const;
  PlannerStatistics statistics() const;

 private:
  struct Workspace;
  PlannerConfig config_;
  AttachmentRates rates_;
  std::unique_ptr<Workspace> workspace_;  // scratch space and threads; not planning state
};

/// Looks for one way to complete `state`: up to `attempts` runs of Algorithm 1. Returns the
/// assembly order found, or nullopt if every run got stuck (which suggests, but does not
/// prove, that the state is dead).
std::optional<std::vector<Cell>> findCompletion(const AssemblyState& state, uint64_t seed,
                                                int attempts);
/// The same with a generator of the caller's (reset to `state`; saves its allocation).
std::optional<std::vector<Cell>> findCompletion(const AssemblyState& state, uint64_t seed,
                                                int attempts, SequenceGenerator& generator);

}  // namespace swarmbuild
