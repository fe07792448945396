#pragma once

#include "maps/cell.hpp"
#include "planner/sim_time.hpp"
#include "world/bus/messages.hpp"

#include <cstdint>
#include <map>
#include <memory>
#include <vector>

namespace swarmbuild {

/// The caches of the structure (DESIGN.md section 4): every cube and every ground cell of the
/// work area keeps the newest site set it has received. A cache receives each set after its own
/// exponential delay, unless it misses it; both are drawn from a stream keyed by (cache, epoch),
/// so a cache's content at any time is computed when it is read, exactly as if every delivery
/// had been an event (which would cost caches x sets events). Not thread safe.
class StructureCaches {
 public:
  struct Config {
    double leaseSeconds = 300;  ///< A published site's lease.
    int radius = 3;             ///< Sites a cache keeps: within this Chebyshev distance; -1: all.
    double loss = 0;            ///< Probability that a cache misses a site set, [0, 1).
    double meanDelay = 0.5;     ///< Mean delay of a site set to each cache, seconds.
  };
  StructureCaches(uint64_t seed, Config config) : seed_(seed), config_(config) {}

  /// Cell `c` holds a cache from `since` on (sets published before never reach it).
  void addHolder(Cell c, SimTime since);
  bool isHolder(Cell c) const { return holders_.count(c) != 0; }

  /// A site set published at `t`. Counts one message per cache that exists now into `sent`,
  /// and those that cache misses into `lost`.
  void publish(SimTime t, SiteSet sites, int64_t& sent, int64_t& lost);

  /// The newest set cache `c` holds at `now` whose lease still runs, or null.
  const SiteSet* freshest(Cell c, SimTime now) const;

  /// Whether `site` is promoted in `sites` as cache `holder` keeps it (within its radius).
  bool holds(const SiteSet& sites, Cell holder, Cell site) const;
  /// Whether a cache at `holder` keeps sites at `site` (within its radius).
  bool inRadius(Cell holder, Cell site) const {
    return config_.radius < 0 || chebyshev(holder, site) <= config_.radius;
  }
  SimTime lease() const { return fromSeconds(config_.leaseSeconds); }

 private:
  struct Holder {
    uint64_t id;
    SimTime since;
  };
  struct Publication {
    SimTime t;
    SiteSet sites;
  };
  struct Delivery {
    bool lost;
    SimTime delay;
  };
  Delivery delivery(const Holder& h, const Publication& p) const;

  uint64_t seed_;
  Config config_;
  std::map<Cell, Holder> holders_;
  std::vector<Cell> order_;
  std::vector<std::shared_ptr<Publication>> publications_;
};

}  // namespace swarmbuild
