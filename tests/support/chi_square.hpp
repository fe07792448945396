#pragma once
// The chi-square tests of the sampler's distribution (tests/planner): observed counts against
// exact probabilities, and two samplers' counts against each other.

#include "maps/cell.hpp"

#include <boost/math/distributions/chi_squared.hpp>

#include <map>
#include <utility>
#include <vector>

namespace swarmbuild::support {

/// Chi-square statistic's p-value of `observed` counts against `expected` probabilities
/// (cells of probability zero must have no counts: returns 0 then). `degrees`, if given,
/// receives the degrees of freedom.
inline double chiSquarePValue(const std::map<Cell, int>& observed,
                              const std::map<Cell, double>& expected, int total,
                              int* degrees = nullptr) {
  double statistic = 0;
  for (const auto& [cell, count] : observed) {
    if (!expected.count(cell)) return 0.0;
  }
  for (const auto& [cell, p] : expected) {
    const double e = p * total;
    const auto it = observed.find(cell);
    const double o = it == observed.end() ? 0 : it->second;
    statistic += (o - e) * (o - e) / e;
  }
  const int df = static_cast<int>(expected.size()) - 1;
  if (degrees) *degrees = df;
  if (df < 1) return 1.0;
  return boost::math::cdf(boost::math::complement(boost::math::chi_squared(df), statistic));
}

/// The p-value of the two-sample chi-square test of homogeneity of `counts` (cell -> counts
/// of two samplers with equal sample sizes), cells whose expected count per sampler is below 5
/// pooled into one bin. `bins`, if given, receives the number of bins; fewer than two give 1.
inline double homogeneityPValue(const std::map<Cell, std::pair<int, int>>& counts,
                                int* bins = nullptr) {
  std::vector<std::pair<double, double>> cells;
  std::pair<double, double> pooled{0, 0};
  for (const auto& [cell, c] : counts) {
    if ((c.first + c.second) / 2.0 < 5) {
      pooled.first += c.first;
      pooled.second += c.second;
    } else {
      cells.emplace_back(c.first, c.second);
    }
  }
  if (pooled.first + pooled.second > 0) cells.push_back(pooled);
  if (bins) *bins = static_cast<int>(cells.size());
  double statistic = 0;
  for (const auto& [a, b] : cells) {
    const double e = (a + b) / 2;
    statistic += (a - e) * (a - e) / e + (b - e) * (b - e) / e;
  }
  const int df = static_cast<int>(cells.size()) - 1;
  if (df < 1) return 1.0;
  return boost::math::cdf(boost::math::complement(boost::math::chi_squared(df), statistic));
}

}  // namespace swarmbuild::support
