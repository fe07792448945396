#pragma once

#include "world/tank/attraction_trials.hpp"
#include "world/tank/exponential_fit.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace swarmbuild {

/// `swarmbuild tank`: the paper's Fig. 8 in the simulated tank.
struct TankOptions {
  int configuration = 0;  ///< 1, 2 or 3; 0: all three.
  uint64_t seed = 1;
  tank::AttractionConfig config;
  std::string out = "out/tank";
  bool quiet = false;

  /// The field list: the command's flags (with --out and --quiet) and summary parameters.
  template <class Self, class Visitor>
  static void visitFields(Self& self, Visitor& v) {
    v.choice("configuration", self.configuration,
             "Outlet configuration: 1 (open floor), 2 (beside one cube), 3 (corner of an L) or "
             "all",
             FieldChoice<int>{parseConfiguration, showConfiguration});
    v.field("seed", self.seed, "Master seed of the trials", checks::kSeed);
    tank::AttractionConfig::visitFields(self.config, v);
    v.text("out", self.out, "Output directory (trials.csv, summary.json, rates.json, PNG)");
    v.field("quiet", self.quiet, "No progress bar");
  }
  static int parseConfiguration(std::string_view text);
  static std::string showConfiguration(const int& k);
};

int runTank(const TankOptions& options);

}  // namespace swarmbuild
