#pragma once

#include "world/view/scene_builder.hpp"

#include <optional>
#include <string>

namespace swarmbuild {

/// `swarmbuild render RUN`: a picture (and optionally the MRPT scene) of one moment of a run.
struct RenderOptions {
  std::string run;           ///< A run's directory or its events.lcm.
  std::optional<double> at;  ///< Simulated seconds; nullopt: the end of the run.
  std::string out;           ///< The PNG; "": render.png in the run's directory.
  std::string scene;         ///< A .3Dscene file to write too; "": none.
  ViewConfig view;
};

int runRender(const RenderOptions& options);

}  // namespace swarmbuild
