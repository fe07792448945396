#pragma once
// One message of each kind with every field set, arrays and strings not empty: the samples of
// the codec and wire-shape tests. And siteSet, a bare site set for the tests of what caches hold.
#include "world/bus/messages.hpp"

#include <cstdint>
#include <vector>

namespace swarmbuild::support {

inline SiteSet sampleSiteSet() {
  SiteSet s;
  s.utime = 12'000'250;
  s.epoch = 7;
  s.seed = 0xFEDCBA9876543210ULL;  // above INT64_MAX: travels as the bits of an int64
  s.targetVersion = 1;
  s.assembled = 20;
  s.remaining = 12;
  s.status = PlanStatus::kOk;
  s.samples = 40;
  s.failedSamples = 2;
  s.candidates = 9;
  for (int i = 0; i < 3; ++i) {
    Candidate c;
    c.cell = {i, -i, 2};
    c.configuration = 1 + i;
    c.count = 5 + i;
    c.totalCost = 101.25 * (i + 1);
    c.totalCostSquared = 2051.0625 * (i + 1);
    s.sites.push_back(c);
  }
  s.estimate = {30.5, 29.0, 32.0, 20.0, 41.0, true};
  return s;
}

inline PlannerStatus sampleStatus() {
  PlannerStatus s;
  s.utime = 99;
  s.state = NodeState::kDead;
  s.node = "planner-a";
  s.detail = "dead state: all 40 samples got stuck";
  s.epoch = 17;
  s.targetVersion = 2;
  s.target = "wall";
  s.targetCubes = 32;
  s.assembled = 18;
  s.remaining = 14;
  s.held = 1;
  s.offTarget = 3;
  s.planner = {12, 3, SiteHeuristic::kMost, 0, SiteSafety::kNone};
  s.lease = 300'000'000;
  s.rates = {"case2", {1, 100, 1}};
  s.seed = 0x8000000000000001ULL;
  s.changesAccepted = 4;
  s.changesRefused = 5;
  s.reports = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14};
  return s;
}

// A site set of epoch `epoch` published at `utime` that promotes `cells` (in that order), its
// other fields left at their defaults.
inline SiteSet siteSet(int64_t epoch, SimTime utime, const std::vector<Cell>& cells) {
  SiteSet s;
  s.epoch = epoch;
  s.utime = utime;
  for (const Cell& c : cells) {
    Candidate candidate;
    candidate.cell = c;
    s.sites.push_back(candidate);
  }
  return s;
}

}  // namespace swarmbuild::support
