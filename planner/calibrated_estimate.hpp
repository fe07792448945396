#pragma once

// A calibrated estimate of the time left in the paper's Gillespie process (docs/estimator.md):
// the rest of the assembly is simulated forward, stage by stage, the planner's choices mimicked
// on assembly orders drawn from its own sampler, and the sum of the stages' exponential waits is
// read as a mixture, over the simulated paths, of moment-matched gamma laws.
#include "planner/assembly_state.hpp"
#include "planner/attachment_rates.hpp"
#include "planner/config_fields.hpp"
#include "planner/sampling_planner.hpp"

#include <cstdint>
#include <memory>
#include <span>

namespace swarmbuild {

/// Parameters of the calibrated estimate. Defaults are what docs/estimator.md measured.
struct CalibratedEstimateConfig {
  /// Off (the default: on the hand it costs some two hundred times the planner's own work,
  /// docs/estimator.md): stages.csv leaves the calibrated columns empty.
  bool enabled = false;
  int paths = 16;  ///< Simulated paths of the rest of the assembly per stage, >= 1.

  /// Throws Error naming the flag and value when out of range.
  void validate() const { validateFields(*this); }

  /// The field list (planner/config_fields.hpp): flags, checks and summary keys come from it.
  template <class Self, class Visitor>
  static void visitFields(Self& self, Visitor& v) {
    v.field("calibrated-estimate", self.enabled,
            "Write the calibrated time estimate (stages.csv calibrated_*) beside the paper's "
            "(on the hand some two hundred times the CPU time of a run)");
    v.field("calibrated-paths", self.paths,
            "Simulated paths of the rest of the assembly the calibrated estimate takes per stage",
            checks::between(1, 1024, "1 to 1024 paths"));
  }
};

/// The calibrated estimate of one stage, seconds.
struct CalibratedEstimate {
  double expected = 0;  ///< Median of the time left to the last arrival.
  double low = 0;       ///< 2.5 % and 97.5 % quantiles of the time left.
  double high = 0;
  bool valid = false;  ///< False when nothing is promoted or nothing remains.
};

/// Computes calibrated estimates. Owns a sequence generator (its scratch space); draws only
/// from the seeds it is given, never from the planner's streams. Movable, not copyable, not
/// thread safe.
class CalibratedEstimator {
 public:
  explicit CalibratedEstimator(CalibratedEstimateConfig config = {});
  ~CalibratedEstimator();
  CalibratedEstimator(CalibratedEstimator&&) noexcept;
  CalibratedEstimator& operator=(CalibratedEstimator&&) noexcept;

  const CalibratedEstimateConfig& config() const { return config_; }

  /// The time left from `state`, whose promoted sites now are `sites` (their configurations
  /// as published) out of `candidateCount` candidates that sampling found, for a planner with
  /// `planner`'s site count and heuristic and `rates` as the arrival rates. The first stage's
  /// rate is that of `sites`; over config().paths simulated paths drawn from `seed`, each
  /// following four assembly orders sampled by the planner's own sampler (drawn again from
  /// the path's state each time it has built 1.5 % of what was left), each later stage
  /// promotes the N sites (or fewer, if fewer exist or are jointly safe) that the heuristic
  /// would choose among the orders' next sites; the last 33 stages take the planner's own S
  /// samples from the path's state instead. An arrival fills one promoted site in proportion
  /// to its rate (docs/estimator.md). Invalid if `sites` is empty or `state` is complete.
  CalibratedEstimate estimate(const AssemblyState& state, std::span<const Candidate> sites,
                              int candidateCount, const PlannerConfig& planner,
                              const AttachmentRates& rates, uint64_t seed);

 private:
  struct Workspace;
  CalibratedEstimateConfig config_;
  std::unique_ptr<Workspace> workspace_;
};

}  // namespace swarmbuild
