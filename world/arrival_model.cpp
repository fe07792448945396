#include "world/arrival_model.hpp"

#include "maps/error.hpp"

#include <vector>

namespace swarmbuild {

Arrival GillespieArrivals::next(std::span<const Candidate> sites, const AssemblyState& state,
                                const AttachmentRates& rates, Rng& rng) {
  SWARMBUILD_DEMAND(!sites.empty(), "an arrival needs at least one promoted site");
  double total = 0;
  std::vector<double> cumulative;
  cumulative.reserve(sites.size());
  for (const Candidate& site : sites) {
    total += rates.rate(state.configuration(site.cell));
    cumulative.push_back(total);
  }
  Arrival a;
  a.delay = rng.exponential(total);
  const double pick = rng.uniform01() * total;
  a.site = sites.size() - 1;
  for (std::size_t i = 0; i < cumulative.size(); ++i) {
    if (pick < cumulative[i]) {
      a.site = i;
      break;
    }
  }
  return a;
}

}  // namespace swarmbuild
