#pragma once

// `--preset paper` of the planning commands (assemble, plan, async): the paper's modelling
// choices in one flag. Explicit flags win over it.

#include "maps/error.hpp"
#include "planner/lattice_world.hpp"
#include "planner/sampling_planner.hpp"

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include <string>
#include <string_view>

namespace swarmbuild {

/// A named set of defaults for the planning flags.
enum class Preset {
  kNone,   ///< Our defaults (joint site safety, reachable sites in the 3-D world).
  kPaper,  ///< Tolley & Lipson: each site safe on its own, no free path asked of hollow shapes.
};

inline std::string_view toString(Preset p) { return p == Preset::kPaper ? "paper" : "none"; }

/// Parses "none" or "paper"; throws Error naming the flag and the value otherwise.
inline Preset parsePreset(std::string_view text) {
  if (text == "none") return Preset::kNone;
  if (text == "paper") return Preset::kPaper;
  throw Error(fmt::format("--preset \"{}\": unknown preset; expected none or paper", text));
}

/// The field of the preset (planner/config_fields.hpp): the flag --preset, key `preset`.
struct PresetConfig {
  Preset preset = Preset::kNone;

  template <class Self, class Visitor>
  static void visitFields(Self& self, Visitor& v) {
    v.choice(
        "preset", self.preset,
        "none: our defaults; paper: the paper's choices, --site-safety none and --world "
        "3d-open (explicit flags win; docs/paper-results.md)",
        FieldChoice<Preset>{parsePreset, [](const Preset& p) { return std::string(toString(p)); }});
  }
};

/// Applies `preset` to the planning values after `cmd` is parsed: each value the preset sets
/// is set unless its flag was given on the command line.
inline void applyPreset(const CLI::App& cmd, Preset preset, LatticeWorld& world,
                        PlannerConfig& planner) {
  if (preset != Preset::kPaper) return;
  auto unset = [&cmd](const char* flag) {
    const CLI::Option* option = cmd.get_option_no_throw(flag);
    return option != nullptr && option->count() == 0;
  };
  if (unset("--site-safety")) planner.siteSafety = SiteSafety::kNone;
  if (unset("--world")) world = LatticeWorld::k3dOpen;
}

}  // namespace swarmbuild
