#pragma once

#include "planner/random.hpp"

#include <array>
#include <cstddef>
#include <span>
#include <string>
#include <string_view>

namespace swarmbuild {

/// Expected attachment times E[k] (seconds) of a site by its configuration k = 1, 2, 3 (the
/// number of occupied face neighbours). A site of configuration k receives modules at rate
/// 1 / E[k] (the paper's section 5).
struct AttachmentRates {
  std::string name;                  ///< "experimental", "case1".."case3" or "custom".
  std::array<double, 3> expected{};  ///< E[1], E[2], E[3] in seconds, each > 0 and finite.

  /// E[k] in seconds, k in {1, 2, 3}.
  double expectedTime(int k) const { return expected[static_cast<std::size_t>(k - 1)]; }
  /// 1 / E[k] in 1/s.
  double rate(int k) const { return 1.0 / expectedTime(k); }

  /// Parses a --rates value: "experimental", "case1", "case2", "case3", "E1,E2,E3" (three
  /// positive numbers of seconds) or the path of a rates file ending in ".json" (an object
  /// with positive numbers "E1", "E2", "E3", as `swarmbuild tank` writes it; other keys are
  /// ignored; the rates are named after the path). Throws Error naming the value, or the file
  /// and the key, and what is accepted.
  static AttachmentRates parse(std::string_view text);
  /// Reads a rates file (see parse()). Throws Error naming the path and what is wrong.
  static AttachmentRates readFile(const std::string& path);

  /// The paper's Fig. 8(d) experiment: three similar times of a few seconds. PLACEHOLDERS: the
  /// paper's measured numbers are not in our copy; these only keep their character (similar,
  /// a few seconds, more outlets attract a little faster). They are deliberately not affine
  /// in k: the sum of k over any complete sequence is the number of contacts of the target,
  /// the same for every order, so with E[k] = a + b k every sequence would cost the same and
  /// the quickest heuristic could not tell sites apart.
  static AttachmentRates experimental();
  /// Test case n in {1, 2, 3}: configuration n takes 100 s, the other two 1 s (section 6.1).
  static AttachmentRates testCase(int n);
};

/// The next module arrival: which promoted site gets it, and after how long.
struct Arrival {
  std::size_t site = 0;  ///< Index into the promoted sites.
  double delay = 0;      ///< Seconds after the current time, >= 0.
};

/// The paper's arrival draw (section 5, Gillespie 1977) among sites whose configurations are
/// `configurations` (non-empty, each in {1, 2, 3}): site i receives modules at rate
/// rates.rate(k_i); the delay is exponential in the summed rate, then the site is drawn in
/// proportion to its rate (two draws from `rng`, in that order). Every Gillespie arrival of
/// the project (the `assemble` loop, the bus reporter) is this one draw.
Arrival drawArrival(std::span<const int> configurations, const AttachmentRates& rates, Rng& rng);

}  // namespace swarmbuild
