#include "world/arrival_model.hpp"

#include <vector>

namespace swarmbuild {

Arrival GillespieArrivals::next(std::span<const Candidate> sites, const AssemblyState& state,
                                const AttachmentRates& rates, Rng& rng) {
  std::vector<int> configurations;
  configurations.reserve(sites.size());
  for (const Candidate& site : sites) configurations.push_back(state.configuration(site.cell));
  return drawArrival(configurations, rates, rng);
}

}  // namespace swarmbuild
