#pragma once

#include "planner/assembly_state.hpp"
#include "planner/attachment_rates.hpp"
#include "planner/random.hpp"
#include "planner/sampling_planner.hpp"

#include <cstddef>
#include <span>

namespace swarmbuild {

/// How cubes arrive at promoted sites: the paper's stochastic process, later robots or Box2D
/// physics. The planner does not know which one feeds it.
class ArrivalModel {
 public:
  virtual ~ArrivalModel() = default;
  /// Draws the next arrival among `sites` (non-empty) given the state and the true attachment
  /// rates of the environment. Draws only from `rng`.
  virtual Arrival next(std::span<const Candidate> sites, const AssemblyState& state,
                       const AttachmentRates& rates, Rng& rng) = 0;
};

/// The paper's arrival model (section 5, Gillespie 1977): site i receives modules at rate
/// 1 / E[k_i] for its configuration k_i now; the delay is exponential in the summed rate and
/// the site is drawn in proportion to its rate.
class GillespieArrivals final : public ArrivalModel {
 public:
  Arrival next(std::span<const Candidate> sites, const AssemblyState& state,
               const AttachmentRates& rates, Rng& rng) override;
};

}  // namespace swarmbuild
